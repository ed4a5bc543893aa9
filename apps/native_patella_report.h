#pragma once
// What `kneesim patella-info` and `kneesim implant-info` print about a native
// patella: its frame, size, facet angles by the four-plane method (Sauer et al.
// 2022), and, for one from a mesh, its ridge, relief and tendon attachments
// (docs/patella.md).

#include <string>

#include "kneesim/implant/native_patella_mesh.h"
#include "kneesim/implant/patellar_facet_angle.h"
#include "kneesim/model/knee_parameters.h"

namespace kneesim::app {

/// The frame (in the mesh's axes), the extents, the four sections and the mean
/// facet angles, one `key: value` a line (mm, deg).
void PrintFacetMeasurement(const FacetAngleMeasurement& m);

/// PrintFacetMeasurement of the reading, then the ridge's position, the articular
/// surface's relief and area, and the poles' attachment centres in N.
void PrintNativePatellaReading(const NativePatellaMeshReading& r);

/// The native patella the parameters give (from patella.native.mesh, or the
/// parametric shape): `source` line, then PrintNativePatellaReading or
/// PrintFacetMeasurement.
void PrintNativePatella(const NativePatellaParameters& p);

}  // namespace kneesim::app
