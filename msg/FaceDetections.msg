# The faces of one image, best first (empty: no face). header = the image's header.
Header header
FaceDetection[] faces
