#pragma once
// The pier series' columns of one pier with a face-pressure profile of two bands, format 2
// (docs/output-format.md), for the tests that write a run record's series by hand.
#include <cstddef>
#include <string>
#include <vector>

namespace pierflow::test {

// Format 1's eight columns (time, net force, velocities) come first, as they were.
inline constexpr std::size_t kFormat1Columns = 8;

inline std::vector<std::string> one_pier_series_columns() {
  return {"t_s",       "Fx_N",     "Fy_N",         "Fz_N",       "vx_m_s",
          "vy_m_s",    "vz_m_s",   "v_impact_m_s", "face_Fx_N",  "face_Fy_N",
          "face_Fz_N", "face_F_N", "face_M_N_m",   "face_zR_m",  "F_N",
          "shear_N",   "M_N_m",    "zR_m",         "face_p1_Pa", "face_p2_Pa"};
}

}  // namespace pierflow::test
