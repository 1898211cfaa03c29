# rlnav::render -- plots and episode videos. The only target that links OpenCV; its public headers
# show only our types, std and Eigen. It reads eval's episode records and metrics (from_records.h).
add_library(rlnav_render STATIC
  src/axes.cpp
  src/bar_chart.cpp
  src/canvas.cpp
  src/from_records.cpp
  src/scene.cpp
  src/image.cpp
  src/time_series.cpp
  src/training_curve.cpp
  src/training_log_csv.cpp
  src/trajectory_plot.cpp
  src/video.cpp)
add_library(rlnav::render ALIAS rlnav_render)
set_target_properties(rlnav_render PROPERTIES EXPORT_NAME render)
target_include_directories(rlnav_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rlnav_render
  PUBLIC Eigen3::Eigen rlnav::eval
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
          $<BUILD_INTERFACE:rlnav_build_flags>)

install(TARGETS rlnav_render EXPORT rlnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
