#pragma once
// A flat, fixed, infinitely massive wall: the plane through `point` with unit `normal` pointing
// into the region where particles live. A particle touches it when its distance to the plane is
// below its radius (LAMMPS fix wall/gran semantics: partner radius infinite, m_eff = m_i).
#include "core/Vec3.hpp"
#include "physics/ContactParams.hpp"

namespace repose {

struct PlaneWall {
  Vec3 point;
  Vec3 normal{0, 0, 1};
  ContactParams params;
};

}  // namespace repose
