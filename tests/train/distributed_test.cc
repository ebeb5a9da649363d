#include "train/distributed.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "nets/checkpoint.h"
#include "train/depth_trainer.h"
#include "train/pose_trainer.h"
#include "tests/train/tiny_data.h"

namespace ddvnb {
namespace {

// A port nothing listens on now (the kernel's pick for a socket bound to port 0).
int FreePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(s, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t length = sizeof(address);
  getsockname(s, reinterpret_cast<sockaddr*>(&address), &length);
  close(s);
  return ntohs(address.sin_port);
}

DistributedOptions Rank(int rank, int world, int port) {
  DistributedOptions o;
  o.rank = rank;
  o.world_size = world;
  o.master_port = port;
  o.timeout_s = 60;
  return o;
}

// Runs `body(rank)` for ranks 0 .. world - 1, each on its own thread (as its own process would), and rethrows the
// first failure.
void OnRanks(int world, const std::function<void(int)>& body) {
  std::vector<std::thread> threads;
  std::vector<std::exception_ptr> errors(world);
  for (int r = 0; r < world; ++r)
    threads.emplace_back([&, r] {
      try {
        body(r);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// Weighted by each rank's samples: sum_r n_r g_r / sum_r n_r, the gradient of the mean loss over all samples; a rank
// with none (and no gradient) counts for nothing. Two parameters of 700k floats each go in two buckets.
TEST(DataParallel, GradientsAreAveragedOverTheSamplesOfAllRanks) {
  const int port = FreePort();
  std::vector<std::vector<float>> first(3), big(3);
  std::vector<double> losses(3);
  OnRanks(3, [&](int r) {
    DataParallel parallel(Rank(r, 3, port));
    torch::Tensor small = torch::zeros({3}, torch::requires_grad()), large = torch::zeros({700000}, torch::requires_grad());
    const int64_t samples = r == 2 ? 0 : r + 2;  // 2, 3, none
    if (samples > 0) {
      small.mutable_grad() = torch::tensor({1.0f, 2.0f, 3.0f}) * float(r + 1);
      large.mutable_grad() = torch::full({700000}, float(10 * (r + 1)));
    }
    losses[r] = parallel.AverageGradients({small, large}, samples, samples > 0 ? 0.5 * (r + 1) : 0.0);
    first[r] = {small.grad()[0].item<float>(), small.grad()[1].item<float>(), small.grad()[2].item<float>()};
    big[r] = {large.grad()[0].item<float>(), large.grad()[699999].item<float>()};
  });
  for (int r = 0; r < 3; ++r) {
    // (2 * 1 + 3 * 2) / 5 = 1.6 times (1, 2, 3); 10 times that for the large one.
    EXPECT_NEAR(first[r][0], 1.6, 1e-6);
    EXPECT_NEAR(first[r][2], 4.8, 1e-6);
    EXPECT_NEAR(big[r][0], 16, 1e-5);
    EXPECT_NEAR(big[r][1], 16, 1e-5);
    EXPECT_NEAR(losses[r], (2 * 0.5 + 3 * 1.0) / 5, 1e-6);
  }
}

TEST(DataParallel, SharesCoverTheBatchInRankOrderAndTheRootsWeightsReachEveryRank) {
  const int port = FreePort();
  std::vector<std::pair<int64_t, int64_t>> shares(3);
  std::vector<float> weight(3);
  OnRanks(3, [&](int r) {
    DataParallel parallel(Rank(r, 3, port));
    shares[r] = parallel.Share(10, 18);
    torch::Tensor w = torch::full({2, 2}, float(r + 7));
    parallel.BroadcastFromRoot({w});
    weight[r] = w[1][1].item<float>();
  });
  EXPECT_EQ(shares[0].first, 10);
  for (int r = 0; r + 1 < 3; ++r) EXPECT_EQ(shares[r].second, shares[r + 1].first);
  EXPECT_EQ(shares[2].second, 18);
  for (int r = 0; r < 3; ++r) EXPECT_NEAR(double(shares[r].second - shares[r].first), 8 / 3.0, 1.0);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(weight[r], 7.0f) << r;
  DataParallel alone(DistributedOptions{});
  EXPECT_EQ(alone.Share(3, 9), std::make_pair(int64_t(3), int64_t(9)));
  EXPECT_EQ(alone.Describe(), "one process");
}

// Runs `alone` (a ddvnb-train line) as one process, then `ranked` as two ranks launched as torchrun launches them;
// the logs go to DIR/NAME.log, NAME0.log and NAME1.log.
void AloneAndAsTwoRanks(const testing::TempDir& dir, const std::string& alone, const std::string& ranked,
                        const std::string& name) {
  ASSERT_EQ(std::system((alone + " >" + dir.Path(name + ".log") + " 2>&1").c_str()), 0)
      << ReadFile(dir.Path(name + ".log"));
  const std::string ranks = Cat("export WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=", FreePort(),
                                " DDVNB_THREADS=1; RANK=1 ", ranked, " >", dir.Path(name + "1.log"), " 2>&1 & RANK=0 ",
                                ranked, " >", dir.Path(name + "0.log"), " 2>&1; zero=$?; wait $!; one=$?; ",
                                "exit $((zero + one))");
  ASSERT_EQ(std::system(("bash -c '" + ranks + "'").c_str()), 0)
      << ReadFile(dir.Path(name + "0.log")) << ReadFile(dir.Path(name + "1.log"));
  EXPECT_NE(ReadFile(dir.Path(name + "1.log")).find("rank 1 of 2"), std::string::npos) << "each rank's log says which";
}

// Two nets' parameters are the same but for rounding: within `tolerance` of their largest weight everywhere, or,
// with `adam_bound` > 0, within it (Adam moves a weight by about lr a step whatever its gradient, so where a gradient
// is rounding noise two runs may step apart by up to 2 lr a step) and within a tenth of it on average.
void ExpectSameWithinRounding(torch::nn::Module& a, torch::nn::Module& b, double tolerance, double adam_bound = 0) {
  const auto pa = a.parameters(), pb = b.parameters();
  ASSERT_EQ(pa.size(), pb.size());
  double largest = 0, scale = 0, sum = 0;
  int64_t count = 0;
  for (size_t i = 0; i < pa.size(); ++i) {
    const torch::Tensor difference = (pa[i] - pb[i]).abs();
    largest = std::max(largest, difference.max().item<double>());
    sum += difference.sum().item<double>();
    count += difference.numel();
    scale = std::max(scale, pa[i].abs().max().item<double>());
  }
  if (adam_bound > 0) {
    EXPECT_LT(largest, adam_bound) << "largest difference " << largest;
    EXPECT_LT(sum / count, 0.1 * adam_bound) << "mean difference " << sum / count;
  } else {
    EXPECT_LT(largest, tolerance * scale) << "largest difference " << largest << " of weights up to " << scale;
  }
}

// The log's first `rows` rows after its header but their seconds (the last column): steps, losses and validation.
std::vector<std::vector<double>> LogRows(const std::string& csv, size_t rows) {
  std::vector<std::vector<double>> values;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  while (values.size() < rows && std::getline(in, line)) {
    std::istringstream fields(line.substr(0, line.rfind(',')));
    values.emplace_back();
    for (std::string field; std::getline(fields, field, ',');) values.back().push_back(std::stod(field));
  }
  return values;
}

// Two logs' first `rows` rows alike to the digits they print (6 significant): within 1e-5 of each value, as two sums
// of the same terms in another order can round either side of a last digit (0.558339 and 0.55834).
void ExpectSameLogs(const std::string& a_csv, const std::string& b_csv, size_t rows) {
  const auto a = LogRows(a_csv, rows), b = LogRows(b_csv, rows);
  ASSERT_EQ(a.size(), rows);
  ASSERT_EQ(b.size(), rows);
  for (size_t r = 0; r < rows; ++r) {
    ASSERT_EQ(a[r].size(), b[r].size()) << "row " << r;
    for (size_t c = 0; c < a[r].size(); ++c)
      EXPECT_NEAR(a[r][c], b[r][c], 1e-5 * std::max(std::abs(a[r][c]), 1e-3)) << "row " << r << ", column " << c;
  }
}

// Two ranks of batch 2 take the steps one process of batch 4 takes, on the same pairs in the same order.
TEST(DataParallel, TwoRanksTrainThePoseNetAsOneProcessOfTwiceTheBatch) {
  testing::TempDir dir;
  const std::string data = testing::TinyDataset(dir, 12, 2);
  const auto train = [&](int batch, const std::string& out, int epochs = 2) {
    return Cat(DDVNB_TRAIN_APP, " pose --config ", testing::kConfigs, "lite/pose.yaml --set device=cpu --set image_size=64",
               " --set train.pairs_per_epoch=8 --set train.epochs=", epochs, " --set train.batch_size=", batch,
               " --data ", data, " --out ", out);
  };
  AloneAndAsTwoRanks(dir, train(4, dir.Path("alone")), train(2, dir.Path("ranks")), "pose");
  const PoseTrainOptions options = ReadPoseTrainOptions(testing::ProfileConfig("lite/pose.yaml", {"image_size=64"}));
  PoseNet a(options.net), b(options.net);
  LoadNet(*a, options.net.Describe(), dir.Path("alone/pose_net.pt"));
  LoadNet(*b, options.net.Describe(), dir.Path("ranks/pose_net.pt"));
  ExpectSameWithinRounding(*a, *b, 1e-4);
  ExpectSameLogs(ReadFile(dir.Path("ranks/train_log.csv")), ReadFile(dir.Path("alone/train_log.csv")), 2);
  // Resumed, every rank restores the checkpoint: one epoch, then a resume to the second, is the straight run.
  AloneAndAsTwoRanks(dir, "true", train(2, dir.Path("resumed"), 1), "first");
  AloneAndAsTwoRanks(dir, "true", train(2, dir.Path("resumed")) + " --resume", "second");
  PoseNet c(options.net);
  LoadNet(*c, options.net.Describe(), dir.Path("resumed/pose_net.pt"));
  EXPECT_TRUE(testing::SameParameters(*b, *c));
}

// The same for the depth net's CycleGAN: generators and discriminators step on the gradients of the whole batch
// (the image pools, per rank, return what they are given until they hold 50 images).
TEST(DataParallel, TwoRanksTrainTheDepthNetAsOneProcessOfTwiceTheBatch) {
  testing::TempDir dir;
  const std::string data = testing::TinyDataset(dir, 8, 2, /*rgb=*/true);
  const auto train = [&](int batch, const std::string& out) {
    return Cat(DDVNB_TRAIN_APP, " depth --config ", testing::kConfigs, "lite/cyclegan.yaml --set device=cpu",
               " --set image_size=64 --set train.pairs_per_epoch=4 --set train.epochs=2 --set train.validation_frames=2",
               " --set train.decay_epochs=0 --set train.batch_size=", batch, " --real ", data, " --virtual ", data,
               " --validation ", data, " --out ", out);
  };
  AloneAndAsTwoRanks(dir, train(2, dir.Path("alone")), train(1, dir.Path("ranks")), "depth");
  const ConfigReader config = testing::ProfileConfig("lite/cyclegan.yaml", {"image_size=64"});
  const DepthTrainOptions options = ReadDepthTrainOptions(config);
  // The first epoch's two steps give the same losses to the digits logged (measured: the second epoch's to 4-5).
  ExpectSameLogs(ReadFile(dir.Path("ranks/train_log.csv")), ReadFile(dir.Path("alone/train_log.csv")), 1);
  const double adam_bound = 2 * options.lr * 4;  // 4 steps
  for (const char* file : {"g_depth.pt", "g_image.pt"}) {
    const ResnetGeneratorOptions& net = std::string(file) == "g_depth.pt" ? options.g_depth : options.g_image;
    ResnetGenerator a(net), b(net);
    LoadNet(*a, net.Describe(), dir.Path(Cat("alone/", file)));
    LoadNet(*b, net.Describe(), dir.Path(Cat("ranks/", file)));
    SCOPED_TRACE(file);
    ExpectSameWithinRounding(*a, *b, 0, adam_bound);
  }
  PatchDiscriminator a(options.d_depth), b(options.d_depth);
  LoadNet(*a, options.d_depth.Describe(), dir.Path("alone/d_depth.pt"));
  LoadNet(*b, options.d_depth.Describe(), dir.Path("ranks/d_depth.pt"));
  ExpectSameWithinRounding(*a, *b, 0, adam_bound);
}

TEST(DataParallel, BadEnvironmentsAndBackendsAreErrorsNamingThem) {
  EXPECT_ERROR_MENTIONS(Rank(2, 2, 1000).Check(), "RANK");
  EXPECT_ERROR_MENTIONS(Rank(0, 0, 1000).Check(), "WORLD_SIZE");
  DistributedOptions nccl = Rank(0, 2, FreePort());
  nccl.backend = "nccl";
  EXPECT_ERROR_MENTIONS(DataParallel{nccl}, "nccl", "gloo");
  setenv("RANK", "1", 1);
  unsetenv("WORLD_SIZE");
  EXPECT_ERROR_MENTIONS(DistributedFromEnvironment("gloo", 10), "RANK and WORLD_SIZE");
  setenv("WORLD_SIZE", "2", 1);
  unsetenv("MASTER_PORT");
  EXPECT_ERROR_MENTIONS(DistributedFromEnvironment("gloo", 10), "MASTER_ADDR and MASTER_PORT");
  setenv("MASTER_ADDR", "127.0.0.1", 1);
  setenv("MASTER_PORT", "port", 1);
  EXPECT_ERROR_MENTIONS(DistributedFromEnvironment("gloo", 10), "MASTER_PORT", "port");
  setenv("MASTER_PORT", "29999", 1);
  const DistributedOptions read = DistributedFromEnvironment("", 10);
  EXPECT_EQ(read.rank, 1);
  EXPECT_EQ(read.world_size, 2);
  EXPECT_EQ(read.local_rank, 1);
  EXPECT_EQ(read.master_port, 29999);
  EXPECT_EQ(read.backend, torch::cuda::is_available() ? "nccl" : "gloo");
  for (const char* name : {"RANK", "WORLD_SIZE", "MASTER_ADDR", "MASTER_PORT"}) unsetenv(name);
  EXPECT_EQ(DistributedFromEnvironment("gloo", 10).world_size, 1);
}

}  // namespace
}  // namespace ddvnb
