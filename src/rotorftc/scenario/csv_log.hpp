#pragma once
// The CSV flight log: a header of SI column names with units, then one row at t = 0 and one every
// log period. Numbers are written in the shortest form that reads back to the same double, so a
// log is bit-exact and two runs can be compared byte for byte. Per row nothing is allocated.
#include <memory>
#include <string>
#include <vector>

#include "rotorftc/sim/simulation.hpp"
#include "rotorftc/text/atomic_file.hpp"

namespace rotorftc::scenario {

/// Extra columns appended after the plant's (e.g. a controller's references and internals).
class ExtraColumns {
 public:
  virtual ~ExtraColumns() = default;
  virtual std::vector<std::string> names() const = 0;
  /// Writes names().size() values for the current step into out.
  virtual void fill(const sim::StepContext& ctx, double* out) const = 0;
};

/// The plant's columns for n rotors, in order: t_s, x_m ... omega1..n_rpm ... wind_d_mps (see
/// docs/file-formats.md).
std::vector<std::string> plant_columns(int n_rotors);

/// Fills the plant's columns for one step into out (plant_columns(n).size() values).
void fill_plant_columns(const model::MultirotorPlant& plant, const sim::StepContext& ctx,
                        double* out);

class CsvLog final : public sim::Observer {
 public:
  /// Opens `path` for writing through an AtomicFile (throws IoError if it cannot). rate_hz > 0.
  /// dt_s > 0: the time column is sim::step_time_s(k, dt_s) (28.9, not 28.900000000000002);
  /// 0: the step's own time.
  CsvLog(const std::string& path, double rate_hz, const model::MultirotorPlant& plant,
         const ExtraColumns* extra = nullptr, double dt_s = 0.0);
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void on_step(const sim::StepContext& ctx) override;
  void on_end(double t_s, sim::Status status) override;
  long rows() const { return rows_; }
  /// Flushes, fsyncs and puts log.csv in place; throws IoError naming the file and the OS error
  /// if any write failed (what was there before is then kept). Without close() (an exception
  /// during the run) nothing is put in place.
  void close();

 private:
  void write_row(const sim::StepContext& ctx);

  std::unique_ptr<text::AtomicFile> file_;
  std::string path_;
  double dt_s_ = 0.0;
  double period_s_;
  double next_t_s_ = 0.0;
  long rows_ = 0;
  const model::MultirotorPlant& plant_;
  const ExtraColumns* extra_;
  std::vector<double> values_;  // sized once
  std::vector<char> line_;      // sized once
  std::size_t n_plant_ = 0;
};

}  // namespace rotorftc::scenario
