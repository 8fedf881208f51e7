#pragma once
// What `delmesh repair` and `make --repair` say about a repair: the options
// they share, one line for stderr and the JSON object.

#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "delmesh/repair/repair.h"

namespace delmesh::cli {

/// --weld-tolerance, --min-component-faces, --compact, --keep-orientation.
/// Returns them, for a command where they need --repair to mean anything.
std::vector<CLI::Option*> add_repair_options(CLI::App& app, RepairOptions& options, bool for_make);

/// A warning for each of `options` given without --repair (they change
/// nothing then), as for the run options that change nothing.
std::vector<std::string> repair_option_warnings(const std::vector<CLI::Option*>& options,
                                                bool repair);

/// "repaired: 6 polygons triangulated, 1 vertex split (pinched) ..." or
/// "nothing to repair".
std::string repair_summary(const RepairReport& report);

/// {"changed": bool, "triangulated": {"count": n, "faces": [...]}, ...,
/// "components": n, "closed_components": n} and, with `origins`,
/// "vertex_origin" and "face_origin" (one entry per output vertex / face).
nlohmann::json repair_json(const RepairReport& report, bool origins);

}  // namespace delmesh::cli
