#pragma once
// The delmesh subcommands. Each add_*_command registers a subcommand with its
// options on `parent` and returns the function that runs it (after parsing)
// and returns the exit code.

#include <functional>

#include <CLI/CLI.hpp>

namespace delmesh::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Accepts only a plain non-negative decimal integer ("0", "42"), with a
/// readable message otherwise (CLI11's range checks print the double range).
CLI::Validator non_negative_integer();

Command add_make_command(CLI::App& parent);
Command add_check_command(CLI::App& parent);
Command add_convert_command(CLI::App& parent);
Command add_generate_command(CLI::App& parent);
Command add_distance_command(CLI::App& parent);
Command add_idt_command(CLI::App& parent);
Command add_table_command(CLI::App& parent);
Command add_laplacian_command(CLI::App& parent);
Command add_voronoi_command(CLI::App& parent);

}  // namespace delmesh::cli
