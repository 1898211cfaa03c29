# rlnav::render -- plots and episode videos. The only target that links OpenCV; its public headers
# show only our types, std and Eigen. It reads eval's episode records and metrics (from_records.h).
# PNGs go through zlib (png.cpp); videos through OpenCV's videoio, with RLNAV_VIDEO only.
set(rlnav_render_video_libraries)
if(RLNAV_VIDEO)
  set(rlnav_render_video_libraries opencv_videoio)
endif()
rlnav_add_module(render STATIC
  PUBLIC Eigen3::Eigen rlnav::eval
  PRIVATE opencv_core opencv_imgproc ZLIB::ZLIB ${rlnav_render_video_libraries})
target_compile_definitions(rlnav_render PRIVATE RLNAV_VIDEO=$<BOOL:${RLNAV_VIDEO}>)
