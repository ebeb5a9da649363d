#pragma once
// Poses (and optionally frames and a status line) to a navigation system over OpenIGTLink, as 3D Slicer's
// OpenIGTLinkIF receives them: the tracker is a client of its server (18944 by default). Messages are packed by
// the caller and sent by a worker thread, so a slow or absent receiver never holds the tracking up: while there is
// no connection the messages are dropped (a live view wants the newest pose, not a backlog) and a connection is
// tried again every reconnect_interval_s; the first failure is logged once, the rest are counted in the summary.
// Messages go out in the order they were given, each once.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace ddvnb {

struct IgtlSenderOptions {
  std::string host = "127.0.0.1";
  int port = 18944;
  std::string transform_device = "BronchoscopeToCT";  // TRANSFORM: world_from_cam, mm, the airway model's frame
  std::string image_device = "Bronchoscope";          // IMAGE: the frame the depth net saw (RGB)
  std::string status_device = "Navigation";           // STRING: where the scope is, the way to the target
  double reconnect_interval_s = 1.0;
  int send_timeout_ms = 1000;  // a receiver that stops reading loses the connection instead of blocking the worker
  int queue_limit = 256;       // messages waiting while connected; beyond it the oldest are dropped
  void Check(const std::string& context = "igtl") const;
};

// "HOST:PORT" (the port 1-65535); an Error naming `flag` otherwise.
IgtlSenderOptions ParseIgtlAddress(const std::string& address, const std::string& flag = "--igtl");

struct IgtlSenderSummary {
  std::string address;
  int transforms_sent = 0, images_sent = 0, strings_sent = 0;
  int dropped = 0;       // not sent: no connection at the time, or the queue full
  int connections = 0;   // made, the first one included
  int losses = 0;        // connections lost, and attempts that failed
  std::string BriefReport() const;
};

class IgtlSender {
 public:
  using Clock = std::chrono::steady_clock;
  explicit IgtlSender(const IgtlSenderOptions& options);
  ~IgtlSender();
  IgtlSender(const IgtlSender&) = delete;
  IgtlSender& operator=(const IgtlSender&) = delete;

  // `frame` identifies the pose for SentAt. `timestamp_s` is the frame's time (the message header's).
  void SendTransform(int frame, double timestamp_s, const Eigen::Isometry3d& world_from_cam);
  void SendImage(double timestamp_s, const cv::Mat3b& bgr);
  void SendString(double timestamp_s, const std::string& text);

  // Waits up to `drain_s` for the queue to empty, then disconnects. Idempotent.
  IgtlSenderSummary Close(double drain_s = 2.0);
  // When the transform of each frame 0..frames-1 left (after Close); Clock::time_point() where it was not sent.
  std::vector<Clock::time_point> TransformSentTimes(int frames) const;

  struct State;  // shared with the worker, which may outlive a Close that gave up on it

 private:
  void Enqueue(std::string bytes, char kind, int transform_frame);
  IgtlSenderOptions options_;
  std::shared_ptr<State> state_;
  bool closed_ = false;
  IgtlSenderSummary summary_;
};

}  // namespace ddvnb
