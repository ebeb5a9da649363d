epoch: 16
chosen_by: lowest mean ATE of the dual-loop tracker over 3 sequences
datasets: [out/train-lite/selection]
mean_ate_mm: 50.92
mean_sr5_percent: 20.50
mean_sr10_percent: 25.82
validation_rmse_mm: 4.7813
