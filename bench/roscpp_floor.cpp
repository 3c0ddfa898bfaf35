// The C++ twin of bench/rospy_floor.py: what the vendor's roscpp node must do at the least.
//   twin PORT MM_PER_COUNT WHEEL_SEPARATION
//       (built by bench/ros1_bench.py with the system's roscpp and the workspace's
//        generated dgvmsg headers; run like the node, in the same roscore, given the
//        chassis's numbers by the bench)
// Subscribes CtrlCmd and writes the control frame at once; a 10 Hz keepalive repeats the
// latest frame; a reader thread selects on the port, reads what arrived in one read,
// parses 52-byte feedback frames and publishes DriverEncounterS, odom and the
// odom -> base_link transform on /tf. No timeout, no checks, no covariance.
#include <ros/ros.h>
#include <dgvmsg/DriverVelocity.h>
#include <dgvmsg/EncounterV.h>
#include <nav_msgs/Odometry.h>
#include <tf2_msgs/TFMessage.h>

#include <fcntl.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

namespace {

constexpr size_t kCmdLen = 14;
constexpr size_t kFbLen = 52;
using Frame = std::array<uint8_t, kCmdLen>;

int g_fd = -1;
std::mutex g_write;
Frame g_latest{};

uint8_t sum8(const uint8_t* p, size_t n) {
  unsigned s = 0;
  for (size_t i = 0; i < n; ++i) s += p[i];
  return static_cast<uint8_t>(s & 0xFF);
}

Frame encode(int left, int right) {
  auto clamp = [](int v) { return v < -3500 ? -3500 : (v > 3500 ? 3500 : v); };
  left = clamp(left);
  right = clamp(right);
  Frame f{};
  f[0] = 0x66; f[1] = 0xAA; f[2] = 0x0B; f[3] = 0x03;
  f[4] = static_cast<uint8_t>((left != 0 ? 1 : 0) | ((right != 0 ? 1 : 0) << 2));
  f[5] = static_cast<uint8_t>((left >> 8) & 0xFF); f[6] = static_cast<uint8_t>(left & 0xFF);
  f[7] = static_cast<uint8_t>((right >> 8) & 0xFF); f[8] = static_cast<uint8_t>(right & 0xFF);
  f[13] = sum8(f.data(), kCmdLen - 1);
  return f;
}

void send(const Frame& f) {
  std::lock_guard<std::mutex> lock(g_write);
  g_latest = f;
  if (::write(g_fd, f.data(), f.size()) < 0) ROS_WARN_THROTTLE(5, "write failed");
}

void onCommand(const dgvmsg::DriverVelocity::ConstPtr& msg) {
  int left = 0, right = 0;
  for (const auto& d : msg->driver) {
    if (d.add == 100) left = d.VRPM;
    else if (d.add == 101) right = d.VRPM;
  }
  send(encode(left, right));
}

uint32_t be32(const uint8_t* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
}

struct Pubs {
  ros::Publisher encounters, odom, tf;
};

// Dead reckoning of each side's mean count, the midpoint step.
struct Odometer {
  double metres_per_count, separation;
  double x = 0, y = 0, th = 0, last_t = -1, last_l = 0, last_r = 0;

  void fill(nav_msgs::Odometry& o, geometry_msgs::TransformStamped& t, const ros::Time& now,
            double left, double right) {
    const double secs = now.toSec();
    double v = 0, w = 0;
    if (last_t >= 0 && secs > last_t) {
      const double dl = (left - last_l) * metres_per_count, dr = (right - last_r) * metres_per_count;
      const double ds = (dl + dr) / 2, dth = (dr - dl) / separation, mid = th + dth / 2;
      x += ds * std::cos(mid);
      y += ds * std::sin(mid);
      th += dth;
      v = ds / (secs - last_t);
      w = dth / (secs - last_t);
    }
    last_t = secs; last_l = left; last_r = right;
    o.header.stamp = t.header.stamp = now;
    o.header.frame_id = t.header.frame_id = "odom";
    o.child_frame_id = t.child_frame_id = "base_link";
    o.pose.pose.position.x = t.transform.translation.x = x;
    o.pose.pose.position.y = t.transform.translation.y = y;
    o.pose.pose.orientation.z = t.transform.rotation.z = std::sin(th / 2);
    o.pose.pose.orientation.w = t.transform.rotation.w = std::cos(th / 2);
    o.twist.twist.linear.x = v;
    o.twist.twist.angular.z = w;
  }
};

void publishFrame(Pubs& pubs, Odometer& odo, const uint8_t* f) {
  dgvmsg::EncounterV out;
  const ros::Time now = ros::Time::now();
  out.cnt.resize(4);
  for (int i = 0; i < 4; ++i) {
    dgvmsg::Encounter& e = out.cnt[i];
    e.header.stamp = now;
    e.now = now;
    e.devadd = 100 + i;
    e.encounter = be32(f + 3 + 4 * i);
    e.DrivStatus = (f[41] >> i) & 1;
  }
  pubs.encounters.publish(out);
  nav_msgs::Odometry odom;
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(1);
  const auto count = [&](int i) { return double(int32_t(be32(f + 3 + 4 * i))); };
  odo.fill(odom, tf.transforms[0], now, (count(0) + count(2)) / 2, (count(1) + count(3)) / 2);
  pubs.odom.publish(odom);
  pubs.tf.publish(tf);
}

void reader(Pubs pubs, Odometer odo) {
  std::vector<uint8_t> buf;
  uint8_t chunk[4096];
  while (ros::ok()) {
    fd_set set;
    FD_ZERO(&set);
    FD_SET(g_fd, &set);
    timeval tv{0, 500000};
    if (::select(g_fd + 1, &set, nullptr, nullptr, &tv) <= 0) continue;
    const ssize_t n = ::read(g_fd, chunk, sizeof chunk);
    if (n <= 0) continue;
    buf.insert(buf.end(), chunk, chunk + n);
    size_t pos = 0;
    while (buf.size() - pos >= kFbLen) {
      const uint8_t* p = buf.data() + pos;
      const bool ok = p[0] == 0x88 && p[1] == 0xBB && (p[2] == 0x2D || p[2] == 0x31) &&
                      sum8(p, kFbLen - 1) == p[kFbLen - 1];
      if (ok) {
        publishFrame(pubs, odo, p);
        pos += kFbLen;
      } else {
        ++pos;
      }
    }
    buf.erase(buf.begin(), buf.begin() + pos);
  }
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "MCtrlNode");
  if (argc < 4) {
    fprintf(stderr, "usage: twin PORT MM_PER_COUNT WHEEL_SEPARATION\n");
    return 2;
  }
  const Odometer odo{std::atof(argv[2]) / 1000.0, std::atof(argv[3])};
  g_fd = ::open(argv[1], O_RDWR | O_NOCTTY);
  if (g_fd < 0) {
    perror(argv[1]);
    return 1;
  }
  termios tio{};
  tcgetattr(g_fd, &tio);
  cfmakeraw(&tio);
  cfsetspeed(&tio, B115200);
  tcsetattr(g_fd, TCSANOW, &tio);
  g_latest = encode(0, 0);
  ros::NodeHandle nh;
  const Pubs pubs{nh.advertise<dgvmsg::EncounterV>("DriverEncounterS", 50),
                  nh.advertise<nav_msgs::Odometry>("odom", 50),
                  nh.advertise<tf2_msgs::TFMessage>("/tf", 100)};
  ros::Subscriber sub = nh.subscribe("CtrlCmd", 1, onCommand, ros::TransportHints().tcpNoDelay());
  std::thread read_thread(reader, pubs, odo);
  std::thread keepalive([] {
    auto next = std::chrono::steady_clock::now();
    while (ros::ok()) {
      next += std::chrono::milliseconds(100);
      std::this_thread::sleep_until(next);
      Frame f;
      {
        std::lock_guard<std::mutex> lock(g_write);
        f = g_latest;
      }
      send(f);
    }
  });
  ROS_INFO("twin ready on %s", argv[1]);
  ros::spin();
  send(encode(0, 0));
  read_thread.join();
  keepalive.join();
  return 0;
}
