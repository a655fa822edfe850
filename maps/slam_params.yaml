# sigma_slam parameters of `make maps` (slam_offline --params; section as in params/*.yaml).
sigma_slam:
  min_observations_to_save: 3   # landmarks seen in >= 3 frames: keeps landmarks.bin small for git
