#pragma once
// Uniform staggered (MAC) grid over the box [0,Lx]x[0,Ly]x[0,Lz]. Pressure and eps_f live at cell
// centres; each velocity component lives on the faces normal to it. All fields are flat arrays
// with x fastest, so that a z-column is a strided line and an x-row is contiguous.
//
//   cell (i,j,k)            : i + nx*(j + ny*k),   0<=i<nx, 0<=j<ny, 0<=k<nz
//   face (i,j,k) of axis c  : faces(c).index(i,j,k), the same layout over one more face than
//                             cells along c: 0<=i<=nx for x-faces (face i is at x = i dx), and so
//                             on. Face (i,j,k) is the low face of cell (i,j,k), so a z-face has
//                             the index of the cell above it.
#include <cstddef>
#include <stdexcept>

#include "fluidbed/core/vec.hpp"

namespace fluidbed {

// The faces normal to one axis: m[d] of them along axis d, x fastest.
struct FaceLayout {
  int m[3];
  std::size_t stride[3];
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + stride[1] * static_cast<std::size_t>(j) + stride[2] * static_cast<std::size_t>(k);
  }
  std::size_t count() const { return stride[2] * static_cast<std::size_t>(m[2]); }
};

struct MacGrid {
  int nx = 1, ny = 1, nz = 1;
  double lx_m = 1, ly_m = 1, lz_m = 1;
  double dx_m = 1, dy_m = 1, dz_m = 1;

  MacGrid() = default;
  MacGrid(int nx_, int ny_, int nz_, const Vec3& box_m)
      : nx(nx_), ny(ny_), nz(nz_), lx_m(box_m.x()), ly_m(box_m.y()), lz_m(box_m.z()) {
    if (nx < 1 || ny < 1 || nz < 1) throw std::invalid_argument("MacGrid: every cell count must be >= 1");
    if (!(lx_m > 0 && ly_m > 0 && lz_m > 0)) throw std::invalid_argument("MacGrid: box sides must be > 0");
    dx_m = lx_m / nx;
    dy_m = ly_m / ny;
    dz_m = lz_m / nz;
  }

  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * ny * nz; }
  double cell_volume_m3() const { return dx_m * dy_m * dz_m; }

  std::size_t cell(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
  }
  // The faces normal to axis c (0: x, 1: y, 2: z).
  FaceLayout faces(int c) const {
    FaceLayout f;
    f.m[0] = nx + (c == 0 ? 1 : 0);
    f.m[1] = ny + (c == 1 ? 1 : 0);
    f.m[2] = nz + (c == 2 ? 1 : 0);
    f.stride[0] = 1;
    f.stride[1] = static_cast<std::size_t>(f.m[0]);
    f.stride[2] = static_cast<std::size_t>(f.m[0]) * static_cast<std::size_t>(f.m[1]);
    return f;
  }
  std::size_t xface(int i, int j, int k) const { return faces(0).index(i, j, k); }
  std::size_t yface(int i, int j, int k) const { return faces(1).index(i, j, k); }
  std::size_t zface(int i, int j, int k) const { return faces(2).index(i, j, k); }

  Vec3 cell_centre(int i, int j, int k) const { return {(i + 0.5) * dx_m, (j + 0.5) * dy_m, (k + 0.5) * dz_m}; }
};

}  // namespace fluidbed
