#include "pil/qemu_link.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace cdpr::pil {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kPollSliceMs = 100;  // how often a wait re-checks that QEMU is still there

std::string Errno(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

std::string ReadTail(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.size() > max_bytes) text = "..." + text.substr(text.size() - max_bytes);
  return text;
}

std::string ExitText(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + std::to_string(WTERMSIG(status));
  return "ended";
}

// The QEMU binary: a path, or a name looked up in PATH as execvp would.
bool FindExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (::access(((dir.empty() ? "." : dir) + "/" + name).c_str(), X_OK) == 0) return true;
  }
  return false;
}

// The forked child: QEMU on the image in `dir`, its semihosting console to a file there; never returns.
[[noreturn]] void ExecQemu(const QemuOptions& options, const std::string& dir, const std::string& console,
                           const char* image_path, pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) _exit(127);
  if (::chdir(dir.c_str()) != 0) _exit(126);
  const int err = ::open("qemu_stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const int null = ::open("/dev/null", O_RDWR);
  if (err >= 0) ::dup2(err, 2);
  if (null >= 0) ::dup2(null, 0), ::dup2(null, 1);
  std::vector<const char*> args = {options.qemu.c_str(),
                                   "-M",
                                   "mps2-an386",
                                   "-cpu",
                                   "cortex-m4",
                                   "-nodefaults",
                                   "-display",
                                   "none",
                                   "-monitor",
                                   "none",
                                   "-serial",
                                   "null",
                                   "-nic",
                                   "none",
                                   "-chardev",
                                   console.c_str(),
                                   "-semihosting-config",
                                   "enable=on,target=native,chardev=sh0",
                                   "-kernel",
                                   image_path};
  if (options.icount) args.insert(args.end(), {"-icount", "shift=0,align=off,sleep=off"});
  args.push_back(nullptr);
  ::execvp(options.qemu.c_str(), const_cast<char* const*>(args.data()));
  std::fprintf(stderr, "exec %s: %s\n", options.qemu.c_str(), std::strerror(errno));
  _exit(127);
}

}  // namespace

bool CheckArmImage(const std::string& path, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "winch image '" + path + "': " + std::strerror(errno);
    return false;
  }
  unsigned char h[20] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  if (in.gcount() != static_cast<std::streamsize>(sizeof h) || std::memcmp(h,
                                                                           "\x7f"
                                                                           "ELF",
                                                                           4) != 0) {
    *error = "winch image '" + path + "': not an ELF file";
    return false;
  }
  const unsigned machine = h[18] | (h[19] << 8);
  if (h[4] != 1 || h[5] != 1 || machine != 40) {
    *error = "winch image '" + path + "': not a 32-bit little-endian ARM ELF (class " + std::to_string(h[4]) +
             ", machine " + std::to_string(machine) + "); build it with the cortex-m4f preset (winch_pil_image)";
    return false;
  }
  return true;
}

// The FIFOs' simulator ends. A read waits at most until the armed deadline and returns 0 early when QEMU
// has gone; why it returned 0 is kept for the error message.
class QemuLink::FdTransport final : public pil_link::LinkTransport {
 public:
  FdTransport(int in, int out, pid_t* pid) : in_(in), out_(out), pid_(pid) {}
  void Arm(std::int64_t timeout_ns) {
    deadline_ = Clock::now() + std::chrono::nanoseconds(timeout_ns);
    why_.clear();
  }
  const std::string& why() const { return why_; }

 private:
  std::size_t DoRead(std::uint8_t* data, std::size_t size) override {
    for (;;) {
      pollfd p{in_, POLLIN, 0};
      const int r = ::poll(&p, 1, kPollSliceMs);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) {
        why_ = Errno("poll");
        return 0;
      }
      if (r > 0) {
        const ssize_t n = ::read(in_, data, size);
        if (n > 0) return static_cast<std::size_t>(n);
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        why_ = n == 0 ? "the link closed" : Errno("read");
        return 0;
      }
      int status = 0;
      if (*pid_ > 0 && ::waitpid(*pid_, &status, WNOHANG) == *pid_) {
        *pid_ = -1;
        why_ = "QEMU " + ExitText(status);
        return 0;
      }
      if (Clock::now() >= deadline_) {
        why_ = "timeout: no answer";
        return 0;
      }
    }
  }
  bool DoWrite(const std::uint8_t* data, std::size_t size) override {
    while (size > 0) {
      const ssize_t n = ::write(out_, data, size);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        why_ = Errno("write");
        return false;
      }
      data += n;
      size -= static_cast<std::size_t>(n);
    }
    return true;
  }

  int in_;
  int out_;
  pid_t* pid_;
  Clock::time_point deadline_{};
  std::string why_;
};

QemuLink::QemuLink() = default;
QemuLink::~QemuLink() { Kill(); }

bool QemuLink::Fail(const std::string& what, std::string* error) {
  *error = what;
  const std::string diagnostics = Diagnostics();
  if (!diagnostics.empty()) *error += " [" + diagnostics + "]";
  return false;
}

std::string QemuLink::Diagnostics() const {
  if (dir_.empty()) return {};
  std::string text;
  const std::string console = ReadTail(dir_ + "/console.txt", 300);
  const std::string qemu = ReadTail(dir_ + "/qemu_stderr.txt", 300);
  if (!console.empty()) text += "image console: " + console;
  // QEMU's one harmless warning (the board's NIC has no peer with -nic none) is left out.
  if (!qemu.empty() && qemu.find("has no peer") == std::string::npos)
    text += (text.empty() ? "" : "; ") + ("qemu: " + qemu);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

bool QemuLink::Start(const QemuOptions& options, const pil_link::StartMessage& start, pil_link::ReadyMessage* ready,
                     std::string* error) {
  Kill();
  if (!CheckArmImage(options.image, error)) return false;
  if (!FindExecutable(options.qemu)) {
    *error = "QEMU '" + options.qemu + "' not found (apt-get install qemu-system-arm, or cdpr_sim --qemu PATH)";
    return false;
  }
  char image_path[4096];
  if (::realpath(options.image.c_str(), image_path) == nullptr) return Fail(Errno(options.image.c_str()), error);
  char pattern[] = "/tmp/cdpr_pil.XXXXXX";
  if (::mkdtemp(pattern) == nullptr) return Fail(Errno("mkdtemp"), error);
  dir_ = pattern;
  const std::string to = dir_ + "/" + pil_link::kToImageFifo;
  const std::string from = dir_ + "/" + pil_link::kFromImageFifo;
  if (::mkfifo(to.c_str(), 0600) != 0 || ::mkfifo(from.c_str(), 0600) != 0) return Fail(Errno("mkfifo"), error);
  // O_RDWR: opening never blocks, whoever opens first; QEMU's death is seen through waitpid, not EOF.
  to_image_ = ::open(to.c_str(), O_RDWR | O_CLOEXEC);
  from_image_ = ::open(from.c_str(), O_RDWR | O_CLOEXEC);
  if (to_image_ < 0 || from_image_ < 0) return Fail(Errno("open FIFO"), error);

  const std::string console = "file,id=sh0,path=" + dir_ + "/console.txt";
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return Fail(Errno("fork"), error);
  if (pid == 0) {
    ExecQemu(options, dir_, console, image_path, parent);
  }
  pid_ = pid;
  transport_ = std::make_unique<FdTransport>(from_image_, to_image_, &pid_);
  endpoint_ = std::make_unique<pil_link::LinkEndpoint>(*transport_);
  tick_timeout_ns_ = options.tick_timeout_ns;

  std::uint8_t payload[pil_link::kMaxPayload];
  const std::size_t n = pil_link::Encode(start, payload, sizeof payload);
  if (n == 0) return Fail("start message too long", error);
  if (!endpoint_->Send(pil_link::MessageType::kStart, payload, n)) return Fail("link: " + transport_->why(), error);
  transport_->Arm(options.start_timeout_ns);
  const pil_link::DecodeResult r = endpoint_->Receive();
  if (r != pil_link::DecodeResult::kFrame) {
    const std::string why = r == pil_link::DecodeResult::kNeedMore ? transport_->why() : pil_link::Name(r);
    return Fail("no ready message from the image (" + why + "); is '" + options.image + "' a winch_pil_image?", error);
  }
  const pil_link::FrameView& f = endpoint_->frame();
  if (!endpoint_->in_sequence() || f.type != pil_link::MessageType::kReady ||
      !pil_link::Decode(f.payload, f.payload_size, *ready)) {
    return Fail("the image's first frame is not a ready message", error);
  }
  return true;
}

bool QemuLink::SendTick(const pil_link::TickMessage& tick, std::string* error) {
  if (!endpoint_ || pid_ <= 0) return Fail("QEMU is not running", error);
  std::uint8_t payload[pil_link::kMaxPayload];
  const std::size_t n = pil_link::Encode(tick, payload, sizeof payload);
  if (n == 0) return Fail("tick message too long", error);
  if (!endpoint_->Send(pil_link::MessageType::kTick, payload, n)) return Fail("link: " + transport_->why(), error);
  return true;
}

bool QemuLink::SendRaw(const std::uint8_t* data, std::size_t size, std::string* error) {
  if (!endpoint_ || pid_ <= 0) return Fail("QEMU is not running", error);
  if (!static_cast<pil_link::LinkTransport&>(*transport_).Write(data, size))
    return Fail("link: " + transport_->why(), error);
  return true;
}

std::uint32_t QemuLink::next_send_sequence() const { return endpoint_ ? endpoint_->next_send_sequence() : 0; }

bool QemuLink::ReceiveReply(pil_link::TickReplyMessage* reply, std::string* error) {
  if (!endpoint_) return Fail("QEMU is not running", error);
  transport_->Arm(tick_timeout_ns_);
  const pil_link::DecodeResult r = endpoint_->Receive();
  if (r == pil_link::DecodeResult::kNeedMore) return Fail("link: " + transport_->why(), error);
  if (r != pil_link::DecodeResult::kFrame) {
    return Fail(std::string("link: a bad frame from the image (") + pil_link::Name(r) + ")", error);
  }
  const pil_link::FrameView& f = endpoint_->frame();
  if (!endpoint_->in_sequence()) {
    return Fail("link: reply out of sequence (" + std::to_string(f.sequence) + ")", error);
  }
  if (f.type != pil_link::MessageType::kTickReply || !pil_link::Decode(f.payload, f.payload_size, *reply)) {
    return Fail("link: the image's reply does not parse", error);
  }
  return true;
}

void QemuLink::Stop() {
  if (pid_ > 0 && endpoint_ && endpoint_->Send(pil_link::MessageType::kStop, nullptr, 0)) {
    for (int i = 0; i < 50 && pid_ > 0; ++i) {  // up to 1 s
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
      else ::usleep(20'000);
    }
  }
  Kill();
}

void QemuLink::Kill() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  Cleanup();
}

void QemuLink::Cleanup() {
  endpoint_.reset();
  transport_.reset();
  if (to_image_ >= 0) ::close(to_image_);
  if (from_image_ >= 0) ::close(from_image_);
  to_image_ = from_image_ = -1;
  if (!dir_.empty()) {
    for (const char* f : {pil_link::kToImageFifo, pil_link::kFromImageFifo, "console.txt", "qemu_stderr.txt"}) {
      ::unlink((dir_ + "/" + f).c_str());
    }
    ::rmdir(dir_.c_str());
    dir_.clear();
  }
}

}  // namespace cdpr::pil
