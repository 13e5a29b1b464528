# Tests of components/face.
find_package(OpenCV REQUIRED COMPONENTS core imgproc highgui videoio imgcodecs)
find_package(X11)

dtr_add_test(face_config SOURCES face_config_test.cpp DEPS dtr::face_core
  LABELS face TIMEOUT 60)
dtr_add_test(face_state_machine SOURCES face_state_machine_test.cpp
  DEPS dtr::face_core dtr::testing LABELS face TIMEOUT 60)
dtr_add_test(face_renderer SOURCES face_renderer_test.cpp DEPS dtr::face_core
  LABELS face TIMEOUT 120)

# These run the dtr-face binary.
dtr_add_test(face_cli SOURCES face_cli_test.cpp DEPS dtr::face_core opencv_imgcodecs
  LABELS face TIMEOUT 120)
add_dependencies(test_face_cli dtr-face)
dtr_add_test(face_live SOURCES face_live_test.cpp
  DEPS dtr::face_core dtr::dds opencv_imgcodecs opencv_videoio LABELS face dds TIMEOUT 180)
add_dependencies(test_face_live dtr-face)
if(X11_FOUND)
  # A real window under Xvfb, captured with Xlib and compared with the headless frame.
  dtr_add_test(face_window SOURCES face_window_test.cpp x11_capture.cpp
    DEPS dtr::face_core dtr::dds opencv_imgcodecs ${X11_LIBRARIES} LABELS face dds TIMEOUT 180)
  target_include_directories(test_face_window SYSTEM PRIVATE ${X11_INCLUDE_DIR})
  add_dependencies(test_face_window dtr-face)
endif()
