# One SIFT keypoint matched between the rectified left and right images and
# triangulated. The left image is the reference image.
float32 u_left          # column of the keypoint in the rectified left image [px]
float32 v_left          # row of the keypoint in the rectified left image [px]
float32 u_right         # column of the matched keypoint in the rectified right image [px]
float32 v_right         # row of the matched keypoint in the rectified right image [px]
geometry_msgs/Point point   # 3D position in the left camera optical frame (header.frame_id of
                            # the enclosing StereoFeatures): x right, y down, z forward [m]
float64[9] covariance   # row-major 3x3 covariance of point [m^2], from pixel noise through the
                        # triangulation Jacobian (depth variance grows with z^4, i.e. sigma_z ~ z^2)
float32 scale           # SIFT keypoint size in the left image [px] (cv::KeyPoint::size)
float32 orientation     # SIFT orientation in the left image [rad], counter-clockwise, in [0, 2pi)
uint8[128] descriptor   # SIFT descriptor of the left keypoint, each bin scaled to 0..255
