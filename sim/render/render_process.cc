#include "sim/render/render_process.h"

#include <poll.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <thread>

#include "sim/render/gl_context.h"

namespace abslam::sim {
namespace {

enum Kind : uint32_t { kRender = 1, kMeter = 2 };

// A request is this header, `bands` uint32 pose counts, then 7 doubles per pose (quaternion
// x y z w, translation): the exact bits the caller gave.
struct Request {  // no padding: every byte sent is defined
  double time_s = 0.0;
  uint32_t kind = 0;
  uint32_t slot = 0;  // kRender: the shared image slot to fill
  uint32_t reproject = 0;
  uint32_t bands = 0;
  uint32_t poses = 0;  // over all bands
  uint32_t unused = 0;
};
static_assert(sizeof(Request) == 32, "Request has padding");

// A reply is this header, then message_bytes of error message when !ok.
struct ReplyHeader {  // no padding either
  uint32_t ok = 0;
  uint32_t message_bytes = 0;
  float mean = 0.f;  // kMeter
  uint32_t unused = 0;
  RenderTimings timings;
  double cpu_s = 0.0;  // the worker's process CPU time so far
};
static_assert(sizeof(ReplyHeader) == 16 + sizeof(RenderTimings) + 8, "ReplyHeader has padding");

bool WriteAll(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

bool ReadAll(int fd, void* data, size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::recv(fd, p, n, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The worker: sets up its renderer, then serves requests until the parent closes the socket.
void ServeRequests(int fd, float* slots, size_t slot_floats, int jobs,
                   const RenderProcesses::Setup& setup) {
  std::unique_ptr<GlRenderer> gl;
  std::string setup_error;
  try {
    gl = std::make_unique<GlRenderer>(setup.camera, true);
    gl->Upload(*setup.scene);
    gl->SetAppearance(setup.appearance);
    if (setup.appearance.street_lamps) gl->SetLamps(setup.lamps);
  } catch (const std::exception& e) {
    setup_error = std::string("set-up failed: ") + e.what();
  }
  std::vector<uint32_t> counts;
  std::vector<double> raw;
  std::vector<std::vector<Rigid3d>> bands;
  for (;;) {
    Request rq;
    if (!ReadAll(fd, &rq, sizeof rq)) return;
    counts.resize(rq.bands);
    raw.resize(static_cast<size_t>(rq.poses) * 7);
    if (!ReadAll(fd, counts.data(), counts.size() * sizeof(uint32_t)) ||
        !ReadAll(fd, raw.data(), raw.size() * sizeof(double))) {
      return;
    }
    ReplyHeader reply;
    std::string message = setup_error;
    if (message.empty()) {
      try {
        bands.assign(rq.bands, {});
        size_t k = 0;
        for (uint32_t b = 0; b < rq.bands; ++b) {
          for (uint32_t i = 0; i < counts[b]; ++i, ++k) {
            if (k >= rq.poses) throw std::logic_error("request: more poses than sent");
            const double* p = &raw[7 * k];
            Rigid3d pose;
            pose.rotation.coeffs() << p[0], p[1], p[2], p[3];
            pose.translation << p[4], p[5], p[6];
            bands[b].push_back(pose);
          }
        }
        if (rq.kind == kMeter) {
          if (bands.size() != 1) throw std::logic_error("request: metering takes one band");
          gl->RenderLinear(bands[0], rq.time_s);
          reply.mean = gl->MeanLuminance();
        } else if (rq.kind == kRender) {
          if (rq.slot >= static_cast<uint32_t>(jobs)) throw std::logic_error("request: bad slot");
          gl->RenderRowsLinear(bands, rq.time_s, rq.reproject != 0, slots + rq.slot * slot_floats);
        } else {
          throw std::logic_error("request: unknown kind " + std::to_string(rq.kind));
        }
      } catch (const std::exception& e) {
        message = e.what();
      }
    }
    reply.ok = message.empty() ? 1 : 0;
    reply.message_bytes = static_cast<uint32_t>(message.size());
    if (gl) reply.timings = gl->timings();
    reply.cpu_s = ProcessCpuSeconds();
    if (!WriteAll(fd, &reply, sizeof reply) || !WriteAll(fd, message.data(), message.size())) {
      return;
    }
  }
}

// It ends with _exit, whatever happens: the parent's atexit handlers, static destructors, stdio
// buffers and sanitizer exit checks are not the child's to run.
[[noreturn]] void WorkerMain(int fd, float* slots, size_t slot_floats, int jobs,
                             const RenderProcesses::Setup& setup) {
  // Only the worker's own socket end stays open (as fd 3): an inherited copy of any other
  // socket (another worker's parent end) would keep that worker from seeing its parent close.
  if (::dup2(fd, 3) < 0) ::_exit(3);
  ::close_range(4, ~0U, 0);
  // No PR_SET_PDEATHSIG: it fires when the forking *thread* ends. The socket serves instead:
  // when the generator exits or dies, its end closes and the worker's next read ends it.
  // A terminal's Ctrl-C reaches the whole process group: the parent handles it (removes its
  // partial output) and closes the socket, which ends the worker.
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  ::setenv("LP_NUM_THREADS", "0", 1);  // read when this process makes its OSMesa screen
  try {
    ServeRequests(3, slots, slot_floats, jobs, setup);
  } catch (...) {
    ::_exit(1);
  }
  ::_exit(0);
}

// How long a worker may take to answer one request before it is taken for hung (a 640x480
// frame takes milliseconds; an 8192 x 8192 one with every blur sub-frame drawn, seconds).
constexpr int kReplyTimeoutS = 300;

}  // namespace

struct RenderProcesses::Reply {
  float mean = 0.f;
};

bool RenderProcesses::CanFork() { return !OffscreenContext::EverCreated(); }

RenderProcesses::RenderProcesses(const Setup& setup, int workers, int jobs_per_worker)
    : w_(setup.camera.width),
      h_(setup.camera.height),
      jobs_per_worker_(jobs_per_worker),
      slot_floats_(static_cast<size_t>(setup.camera.width) * setup.camera.height) {
  if (workers < 1 || jobs_per_worker < 1) {
    throw std::invalid_argument("RenderProcesses: expected at least one worker and one job");
  }
  if (!CanFork()) {
    throw std::runtime_error("render processes: this process has made an OSMesa context already");
  }
  if (!setup.scene) throw std::invalid_argument("RenderProcesses: no prepared scene");
  std::fflush(nullptr);  // nothing buffered before the fork is written twice
  const size_t bytes = slot_floats_ * sizeof(float) * static_cast<size_t>(jobs_per_worker);
  for (int i = 0; i < workers; ++i) {
    Worker k;
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
      Stop();
      throw std::runtime_error(std::string("render processes: socketpair: ") +
                               std::strerror(errno));
    }
    void* mem = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) {
      ::close(sv[0]);
      ::close(sv[1]);
      Stop();
      throw std::runtime_error(std::string("render processes: mmap: ") + std::strerror(errno));
    }
    k.slots = static_cast<float*>(mem);
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      ::close(sv[0]);
      ::close(sv[1]);
      ::munmap(mem, bytes);
      Stop();
      throw std::runtime_error(std::string("render processes: fork: ") + std::strerror(err));
    }
    if (pid == 0) WorkerMain(sv[1], k.slots, slot_floats_, jobs_per_worker, setup);
    ::close(sv[1]);
    k.pid = pid;
    k.fd = sv[0];
    workers_.push_back(k);
  }
}

RenderProcesses::~RenderProcesses() { Stop(); }

void RenderProcesses::Stop() {
  const size_t bytes = slot_floats_ * sizeof(float) * static_cast<size_t>(jobs_per_worker_);
  for (Worker& k : workers_) {
    if (k.fd >= 0) ::close(k.fd);
    k.fd = -1;
  }
  // A worker ends once it has finished the frame in hand; one that has not within 10 s is killed.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (Worker& k : workers_) {
    if (k.pid > 0) {
      int status = 0;
      while (::waitpid(k.pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
          ::kill(k.pid, SIGKILL);
          ::waitpid(k.pid, &status, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      k.pid = -1;
    }
    if (k.slots != nullptr) ::munmap(k.slots, bytes);
    k.slots = nullptr;
  }
}

void RenderProcesses::Submit(int worker, const std::vector<std::vector<Rigid3d>>& bands,
                             double time_s, bool reproject) {
  Worker& k = workers_.at(static_cast<size_t>(worker));
  if (k.submitted - k.retrieved >= jobs_per_worker_) {
    throw std::logic_error("RenderProcesses::Submit: too many frames in flight on a worker");
  }
  Request rq;
  rq.kind = kRender;
  rq.slot = static_cast<uint32_t>(k.submitted % jobs_per_worker_);
  rq.reproject = reproject ? 1 : 0;
  rq.bands = static_cast<uint32_t>(bands.size());
  rq.time_s = time_s;
  std::vector<uint32_t> counts;
  std::vector<double> raw;
  for (const auto& band : bands) {
    counts.push_back(static_cast<uint32_t>(band.size()));
    for (const Rigid3d& p : band) {
      const Eigen::Vector4d& q = p.rotation.coeffs();
      raw.insert(raw.end(),
                 {q[0], q[1], q[2], q[3], p.translation.x(), p.translation.y(), p.translation.z()});
    }
  }
  rq.poses = static_cast<uint32_t>(raw.size() / 7);
  if (!WriteAll(k.fd, &rq, sizeof rq) ||
      !WriteAll(k.fd, counts.data(), counts.size() * sizeof(uint32_t)) ||
      !WriteAll(k.fd, raw.data(), raw.size() * sizeof(double))) {
    throw std::runtime_error(Fate(worker, k.submitted));
  }
  ++k.submitted;
}

std::string RenderProcesses::Fate(int worker, int64_t job) {
  Worker& k = workers_.at(static_cast<size_t>(worker));
  const std::string who =
      "render worker " + std::to_string(worker) + " (pid " + std::to_string(k.pid) + ")";
  int status = 0;
  std::string fate = "closed its socket";
  if (k.pid > 0 && ::waitpid(k.pid, &status, 0) == k.pid) {
    k.pid = -1;
    fate = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                               : "exited with status " + std::to_string(WEXITSTATUS(status));
  }
  return who + " " + fate + " before frame job " + std::to_string(job) + " was done";
}

RenderProcesses::Reply RenderProcesses::Await(int worker, int64_t job) {
  Worker& k = workers_.at(static_cast<size_t>(worker));
  pollfd p{k.fd, POLLIN, 0};
  int ready = 0;
  do {
    ready = ::poll(&p, 1, kReplyTimeoutS * 1000);
  } while (ready < 0 && errno == EINTR);
  if (ready == 0) {
    ::kill(k.pid, SIGKILL);
    throw std::runtime_error(Fate(worker, job) + " (no answer in " +
                             std::to_string(kReplyTimeoutS) + " s: it was killed)");
  }
  ReplyHeader header;
  std::string message;
  bool read = ReadAll(k.fd, &header, sizeof header);
  if (read) {
    message.resize(header.message_bytes);
    read = ReadAll(k.fd, message.data(), message.size());
  }
  if (!read) throw std::runtime_error(Fate(worker, job));
  k.timings = header.timings;
  k.cpu_s = header.cpu_s;
  if (header.ok == 0) {
    throw std::runtime_error("render worker " + std::to_string(worker) + ": " + message);
  }
  Reply reply;
  reply.mean = header.mean;
  return reply;
}

cv::Mat RenderProcesses::Retrieve(int worker) {
  Worker& k = workers_.at(static_cast<size_t>(worker));
  if (k.retrieved >= k.submitted) {
    throw std::logic_error("RenderProcesses::Retrieve: no frame in flight on the worker");
  }
  const int64_t job = k.retrieved;
  Await(worker, job);
  ++k.retrieved;
  return cv::Mat(h_, w_, CV_32F, k.slots + (job % jobs_per_worker_) * slot_floats_);
}

float RenderProcesses::Meter(const Rigid3d& world_from_cam, double time_s) {
  Worker& k = workers_.at(0);
  if (k.retrieved != k.submitted) {
    throw std::logic_error("RenderProcesses::Meter: frames in flight on worker 0");
  }
  Request rq;
  rq.kind = kMeter;
  rq.bands = 1;
  rq.poses = 1;
  rq.time_s = time_s;
  const uint32_t count = 1;
  const Eigen::Vector4d& q = world_from_cam.rotation.coeffs();
  const double raw[7] = {q[0],
                         q[1],
                         q[2],
                         q[3],
                         world_from_cam.translation.x(),
                         world_from_cam.translation.y(),
                         world_from_cam.translation.z()};
  if (!WriteAll(k.fd, &rq, sizeof rq) || !WriteAll(k.fd, &count, sizeof count) ||
      !WriteAll(k.fd, raw, sizeof raw)) {
    throw std::runtime_error(Fate(0, k.submitted));
  }
  return Await(0, k.retrieved).mean;
}

RenderTimings RenderProcesses::timings() const {
  RenderTimings sum;
  for (const Worker& k : workers_) sum += k.timings;
  return sum;
}

double RenderProcesses::cpu_seconds() const {
  double sum = 0.0;
  for (const Worker& k : workers_) sum += k.cpu_s;
  return sum;
}

}  // namespace abslam::sim
