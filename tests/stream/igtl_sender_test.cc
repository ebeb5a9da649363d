#include "stream/igtl_sender.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

#include <gtest/gtest.h>
#include <igtlMessageHeader.h>
#include <igtlServerSocket.h>
#include <igtlTransformMessage.h>

#include "core/error.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

// A receiver made of OpenIGTLink's own server socket and message classes, on a free port.
struct Receiver {
  igtl::ServerSocket::Pointer server = igtl::ServerSocket::New();
  int port = 0;
  Receiver() {
    for (int candidate = 23000 + (::getpid() % 2000); candidate < 26000 && port == 0; candidate += 7)
      if (server->CreateServer(candidate) >= 0) port = candidate;
  }
};

struct ReceivedTransform {
  std::string device;
  double timestamp_s = 0;
  igtl::Matrix4x4 matrix;
};

// The next TRANSFORM on `socket` (other messages skipped); false when the socket has closed.
bool ReceiveTransform(igtl::Socket* socket, ReceivedTransform* out) {
  while (true) {
    igtl::MessageHeader::Pointer header = igtl::MessageHeader::New();
    header->InitPack();
    if (socket->Receive(header->GetPackPointer(), header->GetPackSize()) != header->GetPackSize()) return false;
    header->Unpack();
    if (std::string(header->GetDeviceType()) != "TRANSFORM") {
      socket->Skip(header->GetBodySizeToRead(), 0);
      continue;
    }
    igtl::TransformMessage::Pointer message = igtl::TransformMessage::New();
    message->SetMessageHeader(header);
    message->AllocatePack();
    socket->Receive(message->GetPackBodyPointer(), message->GetPackBodySize());
    if (!(message->Unpack(1) & igtl::MessageHeader::UNPACK_BODY)) return false;  // CRC checked
    out->device = message->GetDeviceName();
    igtl::TimeStamp::Pointer stamp = igtl::TimeStamp::New();
    message->GetTimeStamp(stamp);
    out->timestamp_s = stamp->GetTimeStamp();
    message->GetMatrix(out->matrix);
    return true;
  }
}

// Frame k's pose: a turn of k x 0.1 rad about a tilted axis, 1000 + k mm along x (a scanner frame's offsets).
Eigen::Isometry3d PoseOf(int k) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(1000 + k, -250.5, 12.25 * k);
  return pose;
}

void ExpectPose(const ReceivedTransform& received, int k) {
  const Eigen::Matrix4d truth = PoseOf(k).matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(received.matrix[r][c], truth(r, c), 1e-4 * std::max(1.0, std::abs(truth(r, c))));
  EXPECT_NEAR(received.timestamp_s, 0.04 * k, 1e-6);
  EXPECT_EQ(received.device, "BronchoscopeToCT");
}

TEST(IgtlSenderTest, ParsesAddresses) {
  const IgtlSenderOptions options = ParseIgtlAddress("slicer.lab:18944");
  EXPECT_EQ(options.host, "slicer.lab");
  EXPECT_EQ(options.port, 18944);
  EXPECT_EQ(ParseIgtlAddress("::1:5000").host, "::1");
  for (const char* bad : {"slicer.lab", ":18944", "host:", "host:0", "host:65536", "host:12x", "host:-5"})
    EXPECT_ERROR_MENTIONS(ParseIgtlAddress(bad, "--igtl"), "--igtl", "HOST:PORT");
}

TEST(IgtlSenderTest, SendsEachPoseOnceInOrderAndReconnectsAfterALoss) {
  Receiver receiver;
  ASSERT_GT(receiver.port, 0) << "no free port";
  IgtlSenderOptions options;
  options.port = receiver.port;
  options.reconnect_interval_s = 0.05;
  IgtlSender sender(options);
  igtl::ClientSocket::Pointer socket = receiver.server->WaitForConnection(5000);
  ASSERT_TRUE(socket.IsNotNull());
  for (int k = 0; k < 5; ++k) sender.SendTransform(k, 0.04 * k, PoseOf(k));
  for (int k = 0; k < 5; ++k) {
    ReceivedTransform received;
    ASSERT_TRUE(ReceiveTransform(socket, &received)) << "frame " << k;
    ExpectPose(received, k);
  }
  // The receiver drops the connection; poses go on being given, and the sender finds the server again.
  socket->CloseSocket();
  igtl::ClientSocket::Pointer again;
  int k = 5;
  for (; k < 200 && again.IsNull(); ++k) {
    sender.SendTransform(k, 0.04 * k, PoseOf(k));
    again = receiver.server->WaitForConnection(20);
  }
  ASSERT_TRUE(again.IsNotNull()) << "no reconnection after " << k << " frames";
  const int resumed = k;
  for (int j = 0; j < 5; ++j, ++k) sender.SendTransform(k, 0.04 * k, PoseOf(k));
  // Poses given while there was no connection may be lost; those given once it is back arrive, each once, in order.
  std::vector<int> frames;
  for (ReceivedTransform received; (frames.empty() || frames.back() < k - 1) && ReceiveTransform(again, &received);) {
    const int frame = static_cast<int>(std::lround(received.timestamp_s / 0.04));
    ExpectPose(received, frame);
    frames.push_back(frame);
  }
  for (size_t j = 1; j < frames.size(); ++j) EXPECT_GT(frames[j], frames[j - 1]);
  for (int j = resumed; j < k; ++j) EXPECT_NE(std::find(frames.begin(), frames.end(), j), frames.end()) << "frame " << j;
  const IgtlSenderSummary summary = sender.Close();
  EXPECT_EQ(summary.connections, 2) << summary.BriefReport();
  EXPECT_GE(summary.losses, 1) << summary.BriefReport();
  EXPECT_EQ(summary.transforms_sent + summary.dropped, k) << summary.BriefReport();
  const std::vector<IgtlSender::Clock::time_point> sent = sender.TransformSentTimes(k);
  for (int j = 0; j < 5; ++j) EXPECT_NE(sent[j], IgtlSender::Clock::time_point()) << "frame " << j;
}

TEST(IgtlSenderTest, WithoutAReceiverTheCallerIsNeverHeldUp) {
  Receiver receiver;  // bound, then closed: nobody listens there
  ASSERT_GT(receiver.port, 0);
  receiver.server->CloseSocket();
  IgtlSenderOptions options;
  options.port = receiver.port;
  IgtlSender sender(options);
  // Queued and dropped, never waited on (a sender that blocked would hang the test here).
  for (int k = 0; k < 1000; ++k) sender.SendTransform(k, 0.04 * k, PoseOf(k));
  const IgtlSenderSummary summary = sender.Close(0.5);
  EXPECT_EQ(summary.transforms_sent, 0);
  EXPECT_EQ(summary.dropped, 1000) << summary.BriefReport();
  EXPECT_EQ(summary.connections, 0);
  EXPECT_GE(summary.losses, 1);
}

}  // namespace
}  // namespace ddvnb
