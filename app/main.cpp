// delmesh: command-line front end of the library. Parses the arguments,
// dispatches to one subcommand, and turns CLI11 parse errors into exit code 2.

#include <malloc.h>

#include <array>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "commands.h"
#include "delmesh/io/atomic_file.h"
#include "common.h"

#ifndef DELMESH_VERSION
#define DELMESH_VERSION "unknown"
#endif

namespace {

int run(int argc, char** argv) {
  using namespace delmesh::cli;

  CLI::App app{
      "delmesh: turn manifold triangle meshes into Delaunay meshes "
      "(Dyer, Zhang, Moeller 2007)",
      "delmesh"};
  app.set_version_flag("--version", std::string("delmesh " DELMESH_VERSION));
  app.require_subcommand(1);
  app.footer(
      "Formats (by extension, any case): .obj .off .ply .stl\n"
      "Run 'delmesh COMMAND --help' for the options of a command.\n"
      "Output paths: a regular file is replaced atomically (temporary file + rename); a\n"
      "device, FIFO or socket is written in place; '-' is stdout (a mesh: --mesh-format); a\n"
      "directory, dangling link or link loop is refused; a write-protected file needs --force.\n"
      "Exit status: 0 success; 1 internal or write error (when a later output such as make's\n"
      "--stats fails, the message says which were written); 2 bad input or usage (nothing is\n"
      "written); 3 the property does not hold: check's mesh is not a Delaunay mesh, or make's\n"
      "output (still written) is not one (not converged within the limits, an edge whose split\n"
      "point double precision cannot hold, or broken by STL float rounding); also\n"
      "idt, and table when no mesh was skipped.");

  using AddCommand = Command (*)(CLI::App&);
  static constexpr std::array<std::pair<std::string_view, AddCommand>, 12> all = {{
      {"make", add_make_command},         {"check", add_check_command},
      {"repair", add_repair_command},     {"convert", add_convert_command},
      {"generate", add_generate_command}, {"distance", add_distance_command},
      {"table", add_table_command},       {"idt", add_idt_command},
      {"laplacian", add_laplacian_command}, {"voronoi", add_voronoi_command},
      {"report", add_report_command},     {"render", add_render_command}}};
  // Only the command named first is built (all for --help and the like):
  // building all twelve took about 0.4 MB of every run's peak memory.
  std::vector<Command> commands;
  for (const auto& [name, add] : all)
    if (argc > 1 && argv[1] == name) commands.push_back(add(app));
  if (commands.empty())
    for (const auto& [name, add] : all) commands.push_back(add(app));
  // CLI11 reports a mistyped command as "a subcommand is required": name it.
  const auto known = [&](const char* name) {
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->check_name(name)) return true;
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::string names;  // from the table, so that none is left out (repair was)
    for (const auto& [name, add] : all) names += (names.empty() ? "" : ", ") + std::string(name);
    print_error(fmt::format("unknown command '{}'; the commands are {} (see delmesh --help)",
                            argv[1], names));
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help, --version: CLI11 prints them
      app.exit(e);
      // As for every command's output: a text that did not reach stdout (a
      // full disk behind a redirection) is a failed write.
      std::cout.flush();
      if (!std::cout) {
        print_error("cannot write to standard output");
        return kExitInternal;
      }
      return kExitOk;
    }
    // Usage errors in the same form as every other error.
    print_error(fmt::format("{} (see delmesh --help, or delmesh COMMAND --help)", e.what()));
    return kExitBadInput;
  }
  for (const auto& command : commands) {
    if (command.app->parsed()) return command.run();
  }
  return kExitBadInput;  // unreachable: require_subcommand(1)
}

// A run killed by a signal leaves no temporary file: remove those of the
// writes in progress, then die of the signal as before.
void on_fatal_signal(int sig) {
  delmesh::remove_pending_temporary_files();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

int main(int argc, char** argv) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ, SIGALRM, SIGUSR1, SIGUSR2})
    std::signal(sig, on_fatal_signal);
  // Large blocks (mesh arrays, file buffers) straight from mmap, so that
  // freeing one returns it to the system at once. glibc otherwise raises the
  // threshold after the first such free and keeps later blocks in its heap,
  // where freed build temporaries inflate the peak memory of a run.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  // Commands map their own exceptions (run_guarded); this catches the rest,
  // e.g. from setting up the parser.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    delmesh::cli::print_error(std::string("internal error: ") + e.what());
  } catch (...) {
    delmesh::cli::print_error("internal error: unknown exception");
  }
  return delmesh::cli::kExitInternal;
}
