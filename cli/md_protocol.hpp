// cli/md_protocol.hpp -- the one driver of the MD run commands built on md::run_schedule:
// md shear, md ratestep, md stop (and its frozen-aging control), md heal, md stickslip.
//
// It reads --from (a packing, a snapshot, a checkpoint or a folder holding one), resolves the
// configuration, resumes a run in its own folder, refuses to replace another run's files
// without --fresh, keeps run.json (segments, wall time) and trace.csv growing at checkpoints,
// and hands a finished run to the command's analysis. What differs between the commands is
// their schedule, their keys and their analysis.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "md/engine.hpp"
#include "md/schedule.hpp"

namespace cli {

//! What a finished (or already finished) run hands to the command's analysis.
struct ProtocolRun {
  const core::Config& cfg;
  const std::filesystem::path& out;
  core::RunInfo& info;         //!< run.json's results (written after the analysis)
  const md::Engine& engine;    //!< the state at the end
  const md::Schedule& schedule;
  bool ran = false;            //!< false: the run was finished already, nothing was run now
  std::filesystem::path file(const std::string& name) const { return out / name; }
};

struct ProtocolCommand {
  std::string tool;      //!< "md ratestep" (also run.json's "tool": a run resumes only its own)
  std::string defaults;  //!< the configuration schema: md's keys and the command's section
  //! true (md shear): a checkpoint from any folder is continued, counters and trace included;
  //! false: a checkpoint from another command's run is a start state (contact ages kept,
  //! counters restarted at 0, a new trace), only this command's own run is continued.
  bool continue_any = false;
  std::function<md::Schedule(const core::Config&)> schedule;
  //! Output intervals (sample, snapshot, checkpoint); default md::shear_from_config's.
  std::function<md::ShearSpec(const core::Config&)> io;
  //! The command's own files, removed by --fresh with the trace and the checkpoint.
  std::vector<std::string> outputs;
  //! Analysis and figures of a finished run (run.json is written after it).
  std::function<void(ProtocolRun&)> after;
  //! Called at the end of segment k with the state, before its checkpoint (e.g. md stop keeps
  //! the stop state).
  std::function<void(const md::Engine&, std::size_t k, const std::filesystem::path& out)> on_segment;
  //! An extra observer of the run (e.g. md heal's windows): made with the configuration, the
  //! schedule, the run's folder, the folder of the run it continues (empty for a new run) and
  //! the step it continues from; its checkpoint() is called before the run's own files are.
  std::function<std::shared_ptr<md::ShearObserver>(const core::Config&, const md::Schedule&,
                                                   const std::filesystem::path& out,
                                                   const std::filesystem::path& earlier, std::int64_t step)>
      observer;
};

//! Runs (or resumes) the command: returns true when the run is finished.
bool run_protocol(const ProtocolCommand& cmd, const RunOptions& opt, const std::string& from, bool fresh);

//! The file behind --from: a checkpoint, a packing or snapshot (.xyz) or a folder holding one
//! (checkpoint.bin, packing.xyz, last.xyz, looked for in that order).
std::filesystem::path resolve_from(const std::filesystem::path& from);

//! Adds --from (required) and --fresh to a protocol subcommand and runs it.
void add_protocol_command(CLI::App* group, const std::string& name, const std::string& help,
                          std::function<ProtocolCommand()> make, const std::string& default_out);

}  // namespace cli
