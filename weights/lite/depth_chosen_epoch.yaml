epoch: 16
chosen_by: lowest mean ATE of the dual-loop tracker over 3 sequences
datasets: [out/train-fisheye/selection]
mean_ate_mm: 55.88
mean_sr5_percent: 15.48
mean_sr10_percent: 20.20
validation_rmse_mm: 5.10341
