# Every dependency comes from Debian's packages through find_package; nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
include(RlnavFindBullet)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)
# OpenCV draws (core, imgproc) and, with RLNAV_VIDEO, encodes videos (videoio). PNGs are written
# and read with zlib (render/src/png.cpp), which OpenCV's core links too: imgcodecs, whose Debian
# build links GDAL, GDCM and OpenEXR (about 150 libraries), is not used.
find_package(ZLIB REQUIRED)
if(RLNAV_VIDEO)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
else()
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
endif()
if(RLNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(RLNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
