# OpenCV, only the modules the appliance uses: core imgproc features2d calib3d flann imgcodecs.
# Debian's -dev packages for single modules ship no OpenCVConfig.cmake (that comes with the
# libopencv-dev meta package, which pulls in GUI, video and contrib), so the libraries are
# found one by one. A minimal build from scripts/build-opencv-minimal is found through its
# OpenCVConfig.cmake when RGBDMON_OPENCV_DIR is set.
set(_rgbdmon_cv_modules core imgproc features2d calib3d flann imgcodecs)
add_library(rgbdmon_opencv INTERFACE)
if(RGBDMON_OPENCV_DIR)
  # NO_CMAKE_FIND_ROOT_PATH: a cross build's find root is the sysroot, and the prefix is a
  # build-machine path (e.g. /var/cache/rgbdmon/opencv-minimal-aarch64), not one inside it.
  find_package(OpenCV REQUIRED COMPONENTS ${_rgbdmon_cv_modules} PATHS ${RGBDMON_OPENCV_DIR}
               NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH)
  target_include_directories(rgbdmon_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(rgbdmon_opencv INTERFACE ${OpenCV_LIBS})
  message(STATUS "OpenCV ${OpenCV_VERSION} from ${RGBDMON_OPENCV_DIR}")
else()
  find_path(RGBDMON_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  target_include_directories(rgbdmon_opencv SYSTEM INTERFACE ${RGBDMON_OPENCV_INCLUDE})
  # link order: dependents first
  foreach(m calib3d features2d flann imgcodecs imgproc core)
    find_library(RGBDMON_OPENCV_${m} NAMES opencv_${m} opencv_${m}406 REQUIRED)
    target_link_libraries(rgbdmon_opencv INTERFACE ${RGBDMON_OPENCV_${m}})
  endforeach()
  message(STATUS "OpenCV from ${RGBDMON_OPENCV_INCLUDE}")
endif()
