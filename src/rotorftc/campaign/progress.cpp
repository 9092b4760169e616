#include "rotorftc/campaign/progress.hpp"

#include "rotorftc/text/format.hpp"
#include <unistd.h>

#include <cmath>
#include <string>

namespace rotorftc::campaign {
namespace {
constexpr double kTtyPeriodS = 0.1;     // redraw rate of the bar
constexpr double kPlainPeriodS = 10.0;  // plain lines in logs
constexpr int kBarWidth = 30;
}  // namespace

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (s < 9.95) return text::fixed_text(s, 1) + "s";
  if (t >= 3600) return std::to_string(t / 3600) + "h" + text::zero_padded((t / 60) % 60, 2) + "m";
  if (t >= 60) return std::to_string(t / 60) + "m" + text::zero_padded(t % 60, 2) + "s";
  return std::to_string(t) + "s";
}

Progress::Progress(std::int64_t total, std::int64_t already, bool enabled, std::FILE* out)
    : total_(total),
      already_(already),
      enabled_(enabled),
      tty_(::isatty(::fileno(out)) != 0),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::tick() {
  ++done_;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? kTtyPeriodS : kPlainPeriodS)) return;
  last_ = now;
  draw(false);
}

void Progress::finish() {
  if (!enabled_) return;
  draw(true);
}

void Progress::draw(bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::int64_t finished = already_ + done_;
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  const double left = rate > 0 ? static_cast<double>(total_ - finished) / rate : std::nan("");
  const double frac =
      total_ > 0 ? static_cast<double>(finished) / static_cast<double>(total_) : 1.0;
  // The final line gives no rate: the command prints the one rate of the campaign.
  const std::string rate_text = final ? std::string() : text::fixed_text(rate, 1) + " runs/s, ";
  if (tty_) {
    const int fill = static_cast<int>(frac * kBarWidth);
    std::string bar(kBarWidth, '-');
    for (int i = 0; i < fill && i < kBarWidth; ++i) bar[static_cast<std::size_t>(i)] = '#';
    std::fprintf(out_, "\r[%s] %lld/%lld runs  %s%s %s\033[K", bar.c_str(),
                 static_cast<long long>(finished), static_cast<long long>(total_),
                 rate_text.c_str(), final ? "took" : "left",
                 format_duration(final ? elapsed : left).c_str());
    if (final) std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "campaign: %lld/%lld runs (%.0f%%), %s%s %s\n",
                 static_cast<long long>(finished), static_cast<long long>(total_), 100.0 * frac,
                 rate_text.c_str(), final ? "took" : "left",
                 format_duration(final ? elapsed : left).c_str());
  }
  std::fflush(out_);
}

}  // namespace rotorftc::campaign
