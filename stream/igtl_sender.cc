#include "stream/igtl_sender.h"

#include <csignal>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>

#include <igtlClientSocket.h>
#include <igtlImageMessage.h>
#include <igtlStringMessage.h>
#include <igtlTransformMessage.h>

#include "core/error.h"
#include "core/log.h"

namespace ddvnb {

void IgtlSenderOptions::Check(const std::string& context) const {
  CheckOption(!host.empty(), context, "host", "must not be empty", host);
  CheckOption(port >= 1 && port <= 65535, context, "port", "must be in [1, 65535]", port);
  // OpenIGTLink's header holds a device name of at most 20 bytes.
  for (const auto& [field, name] : {std::pair<const char*, const std::string&>{"transform_device", transform_device},
                                    {"image_device", image_device},
                                    {"status_device", status_device}})
    CheckOption(!name.empty() && name.size() <= 20, context, field, "must be 1-20 characters", name);
  CheckOption(reconnect_interval_s > 0, context, "reconnect_interval_s", "must be > 0", reconnect_interval_s);
  CheckOption(send_timeout_ms > 0, context, "send_timeout_ms", "must be > 0", send_timeout_ms);
  CheckOption(queue_limit >= 1, context, "queue_limit", "must be >= 1", queue_limit);
}

IgtlSenderOptions ParseIgtlAddress(const std::string& address, const std::string& flag) {
  const size_t colon = address.rfind(':');
  IgtlSenderOptions options;
  size_t used = 0;
  int port = 0;
  if (colon != std::string::npos && colon > 0) {
    try {
      port = std::stoi(address.substr(colon + 1), &used);
    } catch (const std::exception&) {  // `used` stays 0
    }
  }
  if (used == 0 || colon + 1 + used != address.size() || port < 1 || port > 65535)
    throw Error(Cat(flag, " must be HOST:PORT with a port in 1-65535 (got '", address, "')"));
  options.host = address.substr(0, colon);
  options.port = port;
  return options;
}

std::string IgtlSenderSummary::BriefReport() const {
  return Cat("igtl ", address, ": ", transforms_sent, " transforms, ", images_sent, " images, ", strings_sent,
             " strings sent; ", dropped, " dropped; ", connections, " connections, ", losses, " lost or refused");
}

struct IgtlSender::State {
  std::mutex mutex;
  std::condition_variable wake, drained;
  struct Message {
    std::string bytes;
    int transform_frame;  // -1: not a transform
    char kind;            // 't'ransform, 'i'mage, 's'tring
  };
  std::deque<Message> queue;
  bool stop = false, sending = false, finished = false;
  IgtlSenderSummary counts;
  std::vector<Clock::time_point> transform_sent;  // by frame
};

namespace {

// The header's timestamp, then the packed bytes.
std::string Packed(igtl::MessageBase& message, double timestamp_s) {
  igtl::TimeStamp::Pointer stamp = igtl::TimeStamp::New();
  stamp->SetTime(timestamp_s);
  message.SetTimeStamp(stamp);
  message.Pack();
  return std::string(static_cast<const char*>(message.GetPackPointer()), message.GetPackSize());
}

// The worker: connects (again) when it has none, then sends what is queued, oldest first.
void SendLoop(std::shared_ptr<IgtlSender::State> state, IgtlSenderOptions options) {
  igtl::ClientSocket::Pointer socket;
  auto next_attempt = IgtlSender::Clock::now();
  bool warned = false;
  const std::string address = Cat(options.host, ":", options.port);
  const auto warn_once = [&](const std::string& what) {
    if (!warned)
      LogWarning(Cat("igtl: ", what, " ", address, "; tracking goes on, a connection is tried every ",
                     options.reconnect_interval_s, " s and poses meanwhile are not sent"));
    warned = true;
  };
  std::unique_lock<std::mutex> lock(state->mutex);
  const auto has_work = [&] { return state->stop || !state->queue.empty(); };
  while (true) {
    if (socket)
      state->wake.wait(lock, has_work);
    else
      state->wake.wait_until(lock, next_attempt, has_work);
    if (state->stop) break;
    if (!socket && IgtlSender::Clock::now() >= next_attempt) {
      lock.unlock();
      igtl::ClientSocket::Pointer attempt = igtl::ClientSocket::New();
      const bool connected = attempt->ConnectToServer(options.host.c_str(), options.port) == 0;
      if (connected) attempt->SetSendTimeout(options.send_timeout_ms);
      lock.lock();
      next_attempt = IgtlSender::Clock::now() + std::chrono::duration_cast<IgtlSender::Clock::duration>(
                                                    std::chrono::duration<double>(options.reconnect_interval_s));
      if (connected) {
        socket = attempt;
        ++state->counts.connections;
      } else {
        ++state->counts.losses;
        warn_once("cannot connect to");
      }
    }
    if (!socket) {  // what waits now would be stale by the time a connection comes
      state->counts.dropped += static_cast<int>(state->queue.size());
      state->queue.clear();
      state->drained.notify_all();
      continue;
    }
    if (state->queue.empty()) continue;
    IgtlSender::State::Message message = std::move(state->queue.front());
    state->queue.pop_front();
    state->sending = true;
    lock.unlock();
    const bool sent = socket->Send(message.bytes.data(), static_cast<int>(message.bytes.size())) == 1;
    const auto sent_at = IgtlSender::Clock::now();
    if (!sent) socket->CloseSocket();
    lock.lock();
    state->sending = false;
    if (sent) {
      if (message.kind == 't') {
        ++state->counts.transforms_sent;
        if (message.transform_frame >= static_cast<int>(state->transform_sent.size()))
          state->transform_sent.resize(message.transform_frame + 1);
        state->transform_sent[message.transform_frame] = sent_at;
      }
      if (message.kind == 'i') ++state->counts.images_sent;
      if (message.kind == 's') ++state->counts.strings_sent;
    } else {
      ++state->counts.dropped;
      ++state->counts.losses;
      socket = nullptr;
      warn_once("lost the connection to");
    }
    if (state->queue.empty()) state->drained.notify_all();
  }
  if (socket) {
    lock.unlock();
    socket->CloseSocket();
    lock.lock();
  }
  state->counts.dropped += static_cast<int>(state->queue.size());
  state->queue.clear();
  state->finished = true;
  state->drained.notify_all();
}

}  // namespace

IgtlSender::IgtlSender(const IgtlSenderOptions& options) : options_(options), state_(std::make_shared<State>()) {
  options_.Check();
  // A peer that closes its end must not kill the tracker with SIGPIPE; the failed send is handled instead.
  std::signal(SIGPIPE, SIG_IGN);
  state_->counts.address = Cat(options_.host, ":", options_.port);
  std::thread(SendLoop, state_, options_).detach();
}

IgtlSender::~IgtlSender() { Close(0); }

void IgtlSender::Enqueue(std::string bytes, char kind, int transform_frame) {
  std::lock_guard<std::mutex> lock(state_->mutex);
  if (state_->stop) {
    ++state_->counts.dropped;
    return;
  }
  if (static_cast<int>(state_->queue.size()) >= options_.queue_limit) {
    state_->queue.pop_front();
    ++state_->counts.dropped;
  }
  state_->queue.push_back({std::move(bytes), transform_frame, kind});
  state_->wake.notify_all();
}

void IgtlSender::SendTransform(int frame, double timestamp_s, const Eigen::Isometry3d& world_from_cam) {
  if (frame < 0) throw Error(Cat("igtl: frame ", frame, " is not a frame index"));
  igtl::TransformMessage::Pointer message = igtl::TransformMessage::New();
  message->SetDeviceName(options_.transform_device.c_str());
  igtl::Matrix4x4 matrix;
  const Eigen::Matrix4d m = world_from_cam.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix[r][c] = static_cast<float>(m(r, c));
  message->SetMatrix(matrix);
  Enqueue(Packed(*message, timestamp_s), 't', frame);
}

void IgtlSender::SendImage(double timestamp_s, const cv::Mat3b& bgr) {
  if (bgr.empty()) throw Error("igtl: an empty frame");
  igtl::ImageMessage::Pointer message = igtl::ImageMessage::New();
  message->SetDeviceName(options_.image_device.c_str());
  message->SetDimensions(bgr.cols, bgr.rows, 1);
  message->SetSpacing(1.0f, 1.0f, 1.0f);
  message->SetScalarTypeToUint8();
  message->SetNumComponents(3);
  message->AllocateScalars();
  auto* rgb = static_cast<uint8_t*>(message->GetScalarPointer());
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x, rgb += 3) {
      const cv::Vec3b& pixel = bgr(y, x);
      rgb[0] = pixel[2], rgb[1] = pixel[1], rgb[2] = pixel[0];
    }
  Enqueue(Packed(*message, timestamp_s), 'i', -1);
}

void IgtlSender::SendString(double timestamp_s, const std::string& text) {
  igtl::StringMessage::Pointer message = igtl::StringMessage::New();
  message->SetDeviceName(options_.status_device.c_str());
  message->SetString(text.c_str());
  Enqueue(Packed(*message, timestamp_s), 's', -1);
}

IgtlSenderSummary IgtlSender::Close(double drain_s) {
  if (closed_) return summary_;
  closed_ = true;
  std::unique_lock<std::mutex> lock(state_->mutex);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(drain_s));
  state_->drained.wait_until(lock, deadline, [&] { return state_->queue.empty() && !state_->sending; });
  state_->stop = true;
  state_->wake.notify_all();
  // The worker closes the socket and says so; one stuck in a connect to an unreachable host is left to the process'
  // exit (it holds the state it needs).
  state_->drained.wait_for(lock, std::chrono::seconds(1), [&] { return state_->finished; });
  summary_ = state_->counts;
  return summary_;
}

std::vector<IgtlSender::Clock::time_point> IgtlSender::TransformSentTimes(int frames) const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  std::vector<Clock::time_point> times = state_->transform_sent;
  times.resize(frames);
  return times;
}

}  // namespace ddvnb
