# One executable per render source file. Tests of internal pieces (axes, canvas) see render/src and
# OpenCV's headers; the video test reads frames back through OpenCV, the PNG test checks the codec
# against OpenCV's. All link OpenCV privately.
set(RLNAV_RENDER_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../../render/src)
foreach(name axes canvas image scene trajectory_plot time_series training_curve bar_chart
             training_log_csv video from_records)
  rlnav_add_test(render_${name}_test SOURCES ${name}_test.cpp LIBS rlnav::render)
endforeach()
foreach(name axes canvas)
  target_include_directories(render_${name}_test PRIVATE ${RLNAV_RENDER_SRC})
  target_link_libraries(render_${name}_test PRIVATE opencv_core opencv_imgproc)
endforeach()
target_link_libraries(render_video_test PRIVATE opencv_core opencv_videoio)
# The PNG codec (render/src/png.cpp, zlib) against OpenCV's imgcodecs, which only this test links.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
rlnav_add_test(render_png_test SOURCES png_test.cpp LIBS rlnav::render)
target_link_libraries(render_png_test PRIVATE opencv_core opencv_imgproc opencv_imgcodecs ZLIB::ZLIB)
