# All stereo-matched SIFT features of one synchronized stereo pair.
Header header            # stamp = the image pair's stamp; frame_id = left camera optical frame
uint32 left_keypoints    # SIFT keypoints detected in the left image (before matching)
uint32 right_keypoints   # SIFT keypoints detected in the right image (before matching)
StereoFeature[] features # the matches, in no particular order
