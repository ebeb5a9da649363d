epoch: 9
chosen_by: lowest mean ATE of the dual-loop tracker over 11 sequences
datasets: [out/train-lite/selection]
mean_ate_mm: 5.05
mean_sr5_percent: 61.82
mean_sr10_percent: 87.12
validation_rmse_mm: 4.537
