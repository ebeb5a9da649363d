epoch: 12
chosen_by: lowest mean ATE of the dual-loop tracker over 3 sequences
datasets: [out/train-fisheye/selection]
mean_ate_mm: 2.77
mean_sr5_percent: 91.34
mean_sr10_percent: 99.39
validation_rmse_mm: 4.94705
