// md/src/shear_output.cpp -- see md/shear_output.hpp.
#include "md/shear_output.hpp"

#include <iomanip>
#include <sstream>

#include "core/atomic_file.hpp"
#include "md/io.hpp"

namespace md {

namespace {
std::string xyz_text(const Engine& e) {
  std::ostringstream s;
  write_xyz(s, e);
  return s.str();
}
}  // namespace

const std::vector<std::string>& trace_columns() {
  static const std::vector<std::string> columns = {
      "t", "strain", "sigma_xy", "p_xx", "p_yy", "l_y", "contacts", "mean_g", "kinetic", "sigma_xy_diss",
      "sigma_yx_diss", "sigma_xy_kin", "sigma_xx", "sigma_yy", "offset", "step", "min_distance_ratio"};
  return columns;
}

ShearOutput::ShearOutput(std::filesystem::path out, std::string meta, bool quiet, std::int64_t last,
                         std::function<void()> on_checkpoint, const std::string& label)
    : out_(std::move(out)), meta_(std::move(meta)), progress_(label, double(last), quiet, "steps"),
      trace_(out_ / "trace.csv", trace_columns(), "step"), on_checkpoint_(std::move(on_checkpoint)) {}

std::size_t ShearOutput::resume_trace(const std::filesystem::path& earlier, std::int64_t step) {
  return trace_.resume(earlier, double(step));
}

void ShearOutput::sample(const Engine& e, const Analysis& a) {
  const auto& o = e.last();
  const double n = double(e.particles().size());
  trace_.add({e.time(), e.strain(), o.interaction.xy, o.p_xx(), o.p_yy(), e.box().ly, double(o.contacts),
              a.mean_g, o.kinetic_energy / n, o.dissipative.xy, o.dissipative.yx, o.kinetic.xy,
              o.interaction.xx, o.interaction.yy, e.box().offset, double(e.step_count()),
              a.min_distance_ratio});
  progress_.set(double(e.step_count()));
}

void ShearOutput::snapshot(const Engine& e) {
  std::ostringstream name;
  name << "snap_" << std::setw(9) << std::setfill('0') << e.step_count() << ".xyz";
  core::write_file_atomic(out_ / name.str(), xyz_text(e));
}

void ShearOutput::checkpoint(const Engine& e, const std::string& state) {
  trace_.flush();
  core::write_file_atomic(out_ / "last.xyz", xyz_text(e));
  write_checkpoint(out_ / "checkpoint.bin", meta_, state);
  if (on_checkpoint_) on_checkpoint_();
}

void ShearOutput::unstable(const std::string& last_good_state) {
  trace_.flush();  // the trace may now run past the good state: the resume drops those rows
  write_checkpoint(out_ / "checkpoint.bin", meta_, last_good_state);
}

}  // namespace md
