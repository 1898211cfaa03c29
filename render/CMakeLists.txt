# rlnav::render -- plots and episode videos. The only target that links OpenCV; its public headers
# show only our types, std and Eigen. It reads eval's episode records and metrics (from_records.h).
rlnav_add_module(render STATIC
  PUBLIC Eigen3::Eigen rlnav::eval
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
