# Face display: the OpenCV renderer and the face state machine (core, no clock, no DDS) and
# the dtr-face executable (window, headless video and snapshots, the render command).
find_package(OpenCV REQUIRED COMPONENTS core imgproc highgui videoio imgcodecs)
find_package(X11)  # optional: checks that $DISPLAY can be opened before OpenCV tries

# Functional core: deterministic render(state, t) and the state machine.
dtr_add_library(face_core
  SOURCES src/band.cpp src/face_config.cpp src/appearance.cpp src/face_state_machine.cpp
          src/face_renderer.cpp src/text_sprites.cpp
  PUBLIC_DEPS dtr::common opencv_core opencv_imgproc)
target_include_directories(dtr_face_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

dtr_add_executable(face
  SOURCES src/main.cpp src/render_command.cpp src/face_node.cpp src/frame_outputs.cpp
  DEPS dtr::face_core dtr::dds CLI11::CLI11 opencv_highgui opencv_videoio opencv_imgcodecs)
target_include_directories(dtr-face SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
if(X11_FOUND)
  target_compile_definitions(dtr-face PRIVATE DTR_FACE_HAVE_X11=1)
  target_include_directories(dtr-face SYSTEM PRIVATE ${X11_INCLUDE_DIR})
  target_link_libraries(dtr-face PRIVATE ${X11_LIBRARIES})
endif()
