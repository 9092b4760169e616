#include "rotorftc/scenario/csv_log.hpp"

#include <charconv>

#include "rotorftc/text/error.hpp"
#include "rotorftc/math/rotation.hpp"

namespace rotorftc::scenario {

std::vector<std::string> plant_columns(int n) {
  std::vector<std::string> c = {"t_s",    "x_m",     "y_m",       "z_m",     "vx_mps", "vy_mps",
                                "vz_mps", "phi_rad", "theta_rad", "psi_rad", "qw",     "qx",
                                "qy",     "qz",      "p_radps",   "q_radps", "r_radps"};
  for (int i = 1; i <= n; ++i) c.push_back("omega" + std::to_string(i) + "_rpm");
  for (int i = 1; i <= n; ++i) c.push_back("omega" + std::to_string(i) + "_cmd_rpm");
  for (const char* name : {"thrust_N", "mx_Nm", "my_Nm", "mz_Nm"}) c.emplace_back(name);
  for (int i = 1; i <= n; ++i) c.push_back("fault" + std::to_string(i));
  for (const char* name : {"wind_n_mps", "wind_e_mps", "wind_d_mps"}) c.emplace_back(name);
  return c;
}

void fill_plant_columns(const model::MultirotorPlant& plant, const sim::StepContext& ctx,
                        double* o) {
  const model::PlantState& s = ctx.state;
  const Vec3 e = math::euler_from_quat(s.q_WB);
  const Wrench U = plant.rotor_wrench(s.rotor_speed_rpm, ctx.input.effectiveness);
  const int n = plant.n_rotors();
  int i = 0;
  o[i++] = ctx.t_s;
  for (int k = 0; k < 3; ++k) o[i++] = s.p_W_m[k];
  for (int k = 0; k < 3; ++k) o[i++] = s.v_W_mps[k];
  for (int k = 0; k < 3; ++k) o[i++] = e[k];
  o[i++] = s.q_WB.w();
  o[i++] = s.q_WB.x();
  o[i++] = s.q_WB.y();
  o[i++] = s.q_WB.z();
  for (int k = 0; k < 3; ++k) o[i++] = s.omega_B_radps[k];
  for (int k = 0; k < n; ++k) o[i++] = s.rotor_speed_rpm[k];
  for (int k = 0; k < n; ++k) o[i++] = ctx.input.rotor_cmd_rpm[k];
  for (int k = 0; k < 4; ++k) o[i++] = U[k];
  for (int k = 0; k < n; ++k) o[i++] = 1.0 - ctx.input.effectiveness[k];
  for (int k = 0; k < 3; ++k) o[i++] = ctx.input.wind_W_mps[k];
}

CsvLog::CsvLog(const std::string& path, double rate_hz, const model::MultirotorPlant& plant,
               const ExtraColumns* extra, double dt_s)
    : file_(std::make_unique<text::AtomicFile>(path)),
      path_(path),
      dt_s_(dt_s),
      period_s_(1.0 / rate_hz),
      plant_(plant),
      extra_(extra) {
  std::vector<std::string> names = plant_columns(plant.n_rotors());
  n_plant_ = names.size();
  if (extra_ != nullptr) {
    const auto more = extra_->names();
    names.insert(names.end(), more.begin(), more.end());
  }
  std::string header;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k) header += ',';
    header += names[k];
  }
  header += '\n';
  file_->write(header);
  values_.assign(names.size(), 0.0);
  line_.assign(names.size() * 32 + 2, '\0');
}

CsvLog::~CsvLog() = default;

void CsvLog::close() { file_->commit(); }

void CsvLog::write_row(const sim::StepContext& ctx) {
  fill_plant_columns(plant_, ctx, values_.data());
  if (extra_ != nullptr) extra_->fill(ctx, values_.data() + n_plant_);
  if (dt_s_ > 0) values_[0] = sim::step_time_s(ctx.step, dt_s_);
  char* p = line_.data();
  char* end = line_.data() + line_.size();
  for (std::size_t k = 0; k < values_.size(); ++k) {
    if (k) *p++ = ',';
    const auto r = std::to_chars(p, end, values_[k]);
    p = r.ptr;
  }
  *p++ = '\n';
  file_->write(line_.data(), static_cast<std::size_t>(p - line_.data()));  // errors: close()
  ++rows_;
}

void CsvLog::on_step(const sim::StepContext& ctx) {
  // Row n is due at n * period; the small tolerance absorbs k * dt rounding.
  if (ctx.t_s + 1e-9 >= next_t_s_) {
    write_row(ctx);
    next_t_s_ = static_cast<double>(rows_) * period_s_;
  }
}

void CsvLog::on_end(double, sim::Status) {}

}  // namespace rotorftc::scenario
