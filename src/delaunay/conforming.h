#pragma once
// Internal: the geometry-preserving refinement behind
// MakeDelaunayOptions::preserve_geometry and the feature threshold.

#include "delmesh/delaunay/make_delaunay.h"
#include "scan.h"

namespace delmesh::detail {

// Fills `report` (all but seconds_total) like make_delaunay's own runner.
// `check_face` (it throws InputError on a face no split can repair) is called
// by the first scan (see ScanOptions), before anything is changed.
void run_conforming(HalfedgeMesh& mesh, Positions& positions, const MakeDelaunayOptions& options,
                    MakeDelaunayReport& report, const FaceCheck& check_face);

}  // namespace delmesh::detail
