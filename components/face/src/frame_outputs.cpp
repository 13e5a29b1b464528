#include "frame_outputs.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#ifdef DTR_FACE_HAVE_X11
#include <X11/Xlib.h>
#endif

namespace dtr::face {

bool display_available(std::string& why) {
  const char* d = std::getenv("DISPLAY");
  if (d == nullptr || *d == '\0') {
    why = "DISPLAY is not set";
    return false;
  }
#ifdef DTR_FACE_HAVE_X11
  // Qt (OpenCV's highgui backend here) aborts the process when it cannot reach the
  // display, so ask Xlib first.
  Display* x = XOpenDisplay(d);
  if (x == nullptr) {
    why = std::string("cannot open display '") + d + "'";
    return false;
  }
  XCloseDisplay(x);
#endif
  return true;
}

FrameOutputs::FrameOutputs(const FaceConfig& cfg, const OutputOptions& options)
    : cfg_(cfg), opt_(options) {
  const cv::Size size(cfg_.screen.width, cfg_.screen.height);
  if (opt_.headless) {
    headless_reason_ = "--headless";
  } else if (display_available(headless_reason_)) {
    try {
      const std::string& title = cfg_.screen.window_title;
      cv::namedWindow(title, cv::WINDOW_NORMAL | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
      cv::resizeWindow(title, size.width, size.height);
      if (cfg_.screen.fullscreen) {
        cv::setWindowProperty(title, cv::WND_PROP_FULLSCREEN, cv::WINDOW_FULLSCREEN);
      }
      windowed_ = true;
    } catch (const cv::Exception& e) {
      headless_reason_ = std::string("opening the window failed: ") + e.what();
    }
  }

  if (!opt_.video.empty()) {
    const std::string& cc = cfg_.video.fourcc;
    const int fourcc = cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]);
    if (!video_.open(opt_.video, cv::CAP_ANY, fourcc, cfg_.video.fps, size, true) ||
        !video_.isOpened()) {
      throw std::runtime_error("cannot open video file '" + opt_.video + "' for writing (codec " +
                               cc + ", " + std::to_string(size.width) + "x" +
                               std::to_string(size.height) + ")");
    }
    video_period_ns_ = static_cast<std::int64_t>(1e9 / cfg_.video.fps);
  }

  if (!opt_.snapshot.empty()) {
    const auto slash = opt_.snapshot.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : opt_.snapshot.substr(0, slash + 1);
    if (::access(dir.c_str(), W_OK) != 0) {
      throw std::runtime_error("snapshot folder '" + dir + "' is not writable (--snapshot " +
                               opt_.snapshot + ")");
    }
    // imwrite picks the format by the extension: the temporary file keeps ".png".
    snapshot_tmp_ = opt_.snapshot + ".tmp.png";
  }
  if (opt_.snapshot_every_s > 0.0) {
    snapshot_period_ns_ = static_cast<std::int64_t>(opt_.snapshot_every_s * 1e9);
  }
  if (video_.isOpened() || !opt_.snapshot.empty()) {
    video_slot_.create(size, CV_8UC3);
    snapshot_slot_.create(size, CV_8UC3);
    writer_ = std::thread([this] { writer_loop(); });
  }
}

void FrameOutputs::writer_failed(const char* what, const char* detail) noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  std::snprintf(writer_error_, sizeof writer_error_, "%s: %s", what, detail);
  writer_error_new_ = true;
}

const char* FrameOutputs::take_writer_error() noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!writer_error_new_) return nullptr;
  writer_error_new_ = false;
  std::memcpy(writer_error_out_, writer_error_, sizeof writer_error_out_);
  return writer_error_out_;
}

void FrameOutputs::writer_loop() noexcept {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || video_pending_ || snapshot_pending_; });
    if (video_pending_) {
      lock.unlock();  // the slot is ours until video_pending_ is cleared
      try {
        video_.write(video_slot_);
        video_frames_.fetch_add(1);
      } catch (const std::exception& e) {
        writer_failed("video", e.what());
      }
      lock.lock();
      video_pending_ = false;
      continue;
    }
    if (snapshot_pending_) {
      lock.unlock();
      try {
        if (!cv::imwrite(snapshot_tmp_, snapshot_slot_)) {
          writer_failed("snapshot", "cv::imwrite failed");
        } else if (std::rename(snapshot_tmp_.c_str(), opt_.snapshot.c_str()) != 0) {
          writer_failed("snapshot rename", std::strerror(errno));
        } else {
          snapshots_.fetch_add(1);
        }
      } catch (const std::exception& e) {
        writer_failed("snapshot", e.what());
      }
      lock.lock();
      snapshot_pending_ = false;
      continue;
    }
    if (stop_) return;
  }
}

FrameOutputs::~FrameOutputs() { close(); }

void FrameOutputs::set_error(const char* what, const char* detail) noexcept {
  std::snprintf(error_, sizeof error_, "%s: %s", what, detail);
}

bool FrameOutputs::show(const cv::Mat& frame, bool changed) noexcept {
  if (!windowed_) return true;
  try {
    if (changed) {
      cv::imshow(cfg_.screen.window_title, frame);
      ++shown_;
    }
    cv::pollKey();  // the window's events (Qt) are processed here, without waiting
    return true;
  } catch (const cv::Exception& e) {
    set_error("window", e.what());
    return false;
  } catch (const std::exception& e) {
    set_error("window", e.what());
    return false;
  }
}

bool FrameOutputs::maybe_write_video(const cv::Mat& frame, std::int64_t now_ns) noexcept {
  if (!video_.isOpened()) return false;
  if (next_video_ns_ == 0) next_video_ns_ = now_ns;
  if (now_ns < next_video_ns_) return false;
  next_video_ns_ += video_period_ns_;
  // Behind by more than a frame (a stall): keep the rate, do not burst.
  if (now_ns - next_video_ns_ > video_period_ns_) next_video_ns_ = now_ns + video_period_ns_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (video_pending_) {
      video_dropped_.fetch_add(1);
      return false;
    }
    frame.copyTo(video_slot_);  // same size and type: no allocation
    video_pending_ = true;
  }
  wake_.notify_one();
  return true;
}

bool FrameOutputs::snapshot_due(std::int64_t now_ns) noexcept {
  if (snapshot_period_ns_ <= 0 || opt_.snapshot.empty()) return false;
  if (now_ns < next_snapshot_ns_) return false;
  next_snapshot_ns_ = now_ns + snapshot_period_ns_;
  return true;
}

bool FrameOutputs::write_snapshot(const cv::Mat& frame) noexcept {
  if (opt_.snapshot.empty()) {
    set_error("snapshot", "no --snapshot file");
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (snapshot_pending_) {
      set_error("snapshot", "the previous snapshot is still being written");
      return false;
    }
    frame.copyTo(snapshot_slot_);
    snapshot_pending_ = true;
  }
  wake_.notify_one();
  return true;
}

void FrameOutputs::close() noexcept {
  if (writer_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;  // pending frames are still written first
    }
    wake_.notify_one();
    writer_.join();
  }
  try {
    if (video_.isOpened()) video_.release();  // writes the index: a playable file
    if (windowed_) {
      cv::destroyAllWindows();
      cv::waitKey(1);
      windowed_ = false;
    }
  } catch (...) {
  }
}

}  // namespace dtr::face
