# sift_stereo parameters (cfg/SiftStereo.cfg names): launch/pipeline.launch and --params.
# The keypoint budget scales with the image: max_keypoints per keypoint_reference_area pixels.
sift_stereo:
  max_keypoints: 600
  keypoint_reference_area: 76800   # 320 x 240
