#pragma once

#include <vector>

#include "cmg/cmg_array.h"
#include "mesh/mesh_data.h"

namespace cmgatlas {

/// The singular surfaces of any array: for every sign set ε ∈ {±1}ⁿ, S_ε(u) = hw Σ ε_i P_i u / |P_i u| over
/// the unit sphere of singular directions u (the surface of ε and of -ε is the same, S_-ε(u) = S_ε(-u), so
/// ε_1 = +1; surfaces equal point for point are kept once; all ε_i = +1 is the envelope, `is_external`).
///
/// The u-sphere is an icosphere of `level` (1 to 7) with a polar cap around each seam ±g_i, where P_i u / |P_i u|
/// turns through the whole gimbal plane: the cap's rings close onto the limit circle (u = ±g_i, CMG i at every angle),
/// so the surface ends on it cleanly, and the surface with ε_i flipped starts from the same circle.
///
/// Per vertex: positions = h_cmg(θ) [N*m*s]; arrays theta<i>_deg (i = 1..n, in (-180, 180]), det_AAT (of A(θ), Eq.
/// 10, zero up to rounding) and singular_class (+1 elliptic, -1 hyperbolic, 0 degenerate; CmgArray::singular_class);
/// colours by class (elliptic orange, hyperbolic blue, degenerate grey).
///
/// CMGs with parallel or opposite gimbal axes (as the roof's pairs) share a gimbal plane: sign sets with the same
/// sums over such groups give one surface, kept once, and those with fewer than two non-zero sums collapse to a circle
/// or a point; they are left out and counted in `collapsed`. Such arrays also have whole sheets of singular states at
/// u along the shared axes (the roof's Eq. 14), which this parametrisation does not produce.
std::vector<MeshData> array_singular_meshes(const CmgArray& array, double hw_Nms, int level, int* collapsed = nullptr);

}  // namespace cmgatlas
