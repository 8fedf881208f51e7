#pragma once
// The delmesh subcommands. Each add_*_command registers a subcommand with its
// options on `parent` and returns the function that runs it (after parsing)
// and returns the exit code.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

namespace delmesh::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Accepts only a plain non-negative decimal integer ("0", "42"), with a
/// readable message otherwise (CLI11's range checks print the double range).
CLI::Validator non_negative_integer();
/// A seed: a plain decimal integer from 0 to 2^64 - 1 (non_negative_integer
/// stops at 19 digits).
CLI::Validator seed_integer();
/// A value that is not empty (CLI11 reads "" as 0 for a number).
CLI::Validator not_empty();
/// A path that is not empty (`--stats ''` would otherwise mean no statistics).
CLI::Validator non_empty_path();

/// `--boundary-split POINT` ('interval' or 'bisector'), shared by make and
/// table so that both say the same.
CLI::Option* add_boundary_split_option(CLI::App& app, std::string& target);

/// `--force` (replace a write-protected output file), for every command that
/// writes files.
CLI::Option* add_force_flag(CLI::App& app, bool& target);
// --threads N: 0 = every CPU the process may use (MakeDelaunayOptions::threads).
CLI::Option* add_threads_option(CLI::App& app, int& target);
// For the duration of a command: lets TBB run `threads` threads where that
// is more than the CPUs (the user asked for them, e.g. to compare outputs),
// and, with more than one, sets TBB up on a thread of its own while the input
// is read (TBB's first arena took 1.4 to 2.3 ms to initialize here).
class ThreadAllowance {
 public:
  explicit ThreadAllowance(int threads);
  ~ThreadAllowance();
  ThreadAllowance(const ThreadAllowance&) = delete;
  ThreadAllowance& operator=(const ThreadAllowance&) = delete;

 private:
  std::shared_ptr<void> control_;
  std::thread warm_up_;
};

/// `--mesh-format FORMAT` (obj, off, ply, stl: the format of a mesh output
/// such as '-', which has no extension), for make, convert and generate.
CLI::Option* add_mesh_format_option(CLI::App& app, std::string& target);

/// `--error-samples N`, shared by make and table; `what` starts the help text.
CLI::Option* add_error_samples_option(CLI::App& app, std::size_t& target, const std::string& what);

Command add_make_command(CLI::App& parent);
Command add_check_command(CLI::App& parent);
Command add_convert_command(CLI::App& parent);
Command add_generate_command(CLI::App& parent);
Command add_distance_command(CLI::App& parent);
Command add_idt_command(CLI::App& parent);
Command add_table_command(CLI::App& parent);
Command add_laplacian_command(CLI::App& parent);
Command add_voronoi_command(CLI::App& parent);
Command add_repair_command(CLI::App& parent);
Command add_report_command(CLI::App& parent);
Command add_render_command(CLI::App& parent);

}  // namespace delmesh::cli
