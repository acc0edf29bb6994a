// cli/md_movie.cpp -- `agingshear md movie --in RUN`: an mp4 of the snapshots of an `md shear`
// run, disks with their true radii coloured by G_tot on one colour scale, tracers in black.
// The frames are drawn by plots/md_movie.py into a temporary folder, then encoded by ffmpeg.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli/commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/plot.hpp"
#include "core/progress.hpp"
#include "core/validate.hpp"
#include "md/io.hpp"
#include "md/movie.hpp"
#include "md/ratemap.hpp"

namespace fs = std::filesystem;

namespace cli {
namespace {

std::string movie_defaults() {
  return R"([movie]
every = 1          # every k-th snapshot becomes a frame (the run's last snapshot always does), >= 1
fps = 10           # frames per second of movie.mp4, 1 .. 120
max_frames = 300   # at most this many frames, evenly thinned, first and last kept (0: no cap), >= 0
color_max = 0.0    # top of the fixed G_tot colour scale (0: the largest G_tot over the frames), >= 0
width = 1000       # frame width in pixels (made even; the height follows L_y / L_x), 64 .. 4096
)";
}

core::Config config_of(const RunOptions& opt) {  // as resolve_config, but creating no folder
  auto cfg = core::Config::from_defaults(movie_defaults());
  if (!opt.config_file.empty()) cfg.merge_file(opt.config_file);
  for (const auto& s : opt.sets) cfg.set(s);
  return cfg;
}

md::MovieSpec spec_of(const core::Config& cfg) {
  md::MovieSpec s;
  s.every = static_cast<int>(cfg.get_int("movie.every"));
  s.fps = static_cast<int>(cfg.get_int("movie.fps"));
  s.max_frames = static_cast<int>(cfg.get_int("movie.max_frames"));
  s.color_max = cfg.get_double("movie.color_max");
  s.width = static_cast<int>(cfg.get_int("movie.width"));
  s.validate();
  return s;
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The encoder: $AGINGSHEAR_FFMPEG, else ffmpeg on PATH.
std::string ffmpeg() {
  if (const char* env = std::getenv("AGINGSHEAR_FFMPEG")) return env;
  return "ffmpeg";
}

// Empty when ffmpeg runs and has the H.264 encoder, otherwise why not.
std::string ffmpeg_problem() {
  const std::string f = quote(ffmpeg());
  if (std::system((f + " -hide_banner -version >/dev/null 2>&1").c_str()) != 0)
    return "md movie: ffmpeg not found (install it: apt-get install -y --no-install-recommends ffmpeg, "
           "or set AGINGSHEAR_FFMPEG)";
  if (std::system((f + " -hide_banner -encoders 2>/dev/null | grep -q libx264").c_str()) != 0)
    return "md movie: this ffmpeg has no libx264 (H.264) encoder (Debian's ffmpeg package has it)";
  return "";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run_md_movie(RunOptions opt, const std::string& in) {
  const fs::path dir = in;
  if (opt.out.empty()) opt.out = (dir / "movie").string();
  // Everything is checked before the output folder is made: bad input writes nothing.
  const md::MovieSpec spec = spec_of(config_of(opt));
  const auto files = md::snapshot_files(dir);
  if (files.empty())
    throw core::Error("--in " + in + ": no snap_<step>.xyz snapshots there (run md shear with md.snapshot_every > 0)");
  if (!opt.no_plot) {
    if (const std::string why = ffmpeg_problem(); !why.empty()) throw core::Error(why);
    if (!core::plotting_problem().empty())
      throw core::Error("md movie: python3 with matplotlib not found (install python3-matplotlib)");
  }
  const auto picked = md::movie_frames(files.size(), spec.every, spec.max_frames);

  // One pass over the frames' snapshots: their time, strain and G_tot range.
  struct Frame {
    fs::path file;
    std::int64_t step;
    double time, strain, rate, lx, ly, mean_g, max_g;
    std::size_t n, tracers;
  };
  std::vector<Frame> frames;
  core::Progress progress("md movie", double(picked.size()), opt.quiet, " snapshots read");
  double gmax = 0.0;
  for (std::size_t i : picked) {
    const md::Snapshot s = md::read_xyz(files[i]);
    Frame f{files[i], s.step, s.time, s.strain, s.box.rate, s.box.lx, s.box.ly, 0.0, 0.0, s.particles.size(), 0};
    for (double g : s.g_tot) f.mean_g += g, f.max_g = std::max(f.max_g, g);
    if (!s.g_tot.empty()) f.mean_g /= double(s.g_tot.size());
    for (auto t : s.particles.tracer) f.tracers += t ? 1 : 0;
    gmax = std::max(gmax, f.max_g);
    frames.push_back(f);
    progress.add(1.0);
  }
  progress.finish();
  const double cmax = spec.color_max > 0.0 ? spec.color_max : (gmax > 0.0 ? gmax : 1.0);

  RunContext run("md movie", movie_defaults(), opt);
  auto& info = run.info;
  core::CsvWriter fc(run.file("frames.csv"), {"frame", "step", "time", "strain", "rate", "lx", "ly", "n",
                                              "tracers", "mean_g_tot", "max_g_tot"});
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    fc.row({double(k), double(f.step), f.time, f.strain, f.rate, f.lx, f.ly, double(f.n), double(f.tracers),
            f.mean_g, f.max_g});
  }
  fc.commit();
  info.result("in", dir.string());
  info.result("snapshots", files.size());
  info.result("frames", frames.size());
  info.result("strain_first", frames.front().strain);
  info.result("strain_last", frames.back().strain);
  info.result("color_max", cmax);
  info.result("color_max_from_data", spec.color_max <= 0.0);
  info.result("g_tot_max", gmax);
  if (opt.no_plot) {
    info.result("movie", nullptr);
    run.finish("md movie: " + std::to_string(frames.size()) + " frames listed in frames.csv, no movie (--no-plot) -> " +
               run.out.string());
    return;
  }

  // The frames, drawn into a temporary folder removed after encoding.
  const fs::path tmp = run.file("frames.tmp");
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  std::vector<std::string> args = {run.file("frames.csv").string(), tmp.string(), core::format_number(cmax),
                                   std::to_string(spec.width)};
  for (const auto& f : frames) args.push_back(f.file.string());
  auto t0 = std::chrono::steady_clock::now();
  if (!core::plot("md_movie.py", args)) {
    fs::remove_all(tmp);
    throw core::Error("md movie: drawing the frames failed (plots/md_movie.py); frames.csv kept in " +
                      run.out.string());
  }
  const double render_s = seconds_since(t0);
  const fs::path first = tmp / "frame_00000.png";
  char last_name[32];
  std::snprintf(last_name, sizeof last_name, "frame_%05zu.png", frames.size() - 1);
  fs::copy_file(first, run.file("movie_first.png"), fs::copy_options::overwrite_existing);
  fs::copy_file(tmp / last_name, run.file("movie_last.png"), fs::copy_options::overwrite_existing);

  // H.264 in yuv420p (what players accept), the frame size made even.
  const fs::path mp4 = run.file("movie.mp4");
  const std::string cmd = quote(ffmpeg()) + " -hide_banner -loglevel error -y -framerate " + std::to_string(spec.fps) +
                          " -i " + quote((tmp / "frame_%05d.png").string()) +
                          " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white' -c:v libx264 -pix_fmt yuv420p"
                          " -crf 23 -movflags +faststart " + quote(mp4.string()) + " </dev/null";
  t0 = std::chrono::steady_clock::now();
  const int rc = std::system(cmd.c_str());
  const double encode_s = seconds_since(t0);
  fs::remove_all(tmp);
  if (rc != 0 || !fs::exists(mp4)) throw core::Error("md movie: ffmpeg failed to encode " + mp4.string());
  const auto bytes = fs::file_size(mp4);
  const double per_frame = render_s / double(frames.size());
  info.result("movie", "movie.mp4");
  info.result("fps", spec.fps);
  info.result("mp4_bytes", bytes);
  info.result("render_seconds", render_s);
  info.result("seconds_per_frame", per_frame);
  info.result("encode_seconds", encode_s);
  run.finish("md movie: " + std::to_string(frames.size()) + " frames (strain " +
             core::format_short(frames.front().strain, 3) + " to " + core::format_short(frames.back().strain, 3) +
             ", G_tot scale 0 to " + core::format_short(cmax, 3) + "), " + core::format_short(per_frame, 3) +
             " s a frame, " + core::format_short(double(bytes) / 1e6, 3) + " MB -> " + mp4.string());
}

}  // namespace

void register_md_movie(CLI::App* group) {
  auto* mv = group->add_subcommand(
      "movie", "An mp4 of an md shear run's snapshots, disks coloured by G_tot, tracers black ([movie]): "
               "movie.mp4, movie_first.png, movie_last.png, frames.csv (default --out: RUN/movie; needs ffmpeg)");
  auto opt = add_run_options(mv, "");
  auto in = std::make_shared<std::string>();
  mv->add_option("--in", *in, "An md shear run folder holding snap_<step>.xyz")->required();
  mv->callback([opt, in] { run_md_movie(*opt, *in); });
}

}  // namespace cli
