// Gas fields written to HDF5 read back with the documented shapes and values.
#include <gtest/gtest.h>

#include <filesystem>

#include "fluidbed/io/gas_fields.hpp"
#include "fluidbed/io/hdf5_util.hpp"

using namespace fluidbed;

TEST(GasOutput, FieldsRoundTripWithDocumentedShapes) {
  GasConfig c;
  c.enabled = true;
  c.cells = {3, 4, 5};
  c.inlet_velocity_m_s = 0.5;
  GasSolver gas(c, Vec3(0.03, 0.04, 0.05), Vec3(0, 0, -9.81));
  gas.step(1e-3);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "fluidbed_test_gas_output.h5";
  {
    h5::Handle file = h5::create_file(path);
    h5::Handle group = h5::create_group(file.id(), "gas");
    write_gas_fields(group.id(), gas);
  }
  h5::Handle file = h5::open_file_read_only(path);
  h5::Handle group = h5::open_group(file.id(), "gas", path.string());
  EXPECT_EQ(h5::read_doubles(group.id(), "pressure", {5, 4, 3}, path.string()), gas.pressure_pa());
  EXPECT_EQ(h5::read_doubles(group.id(), "velocity_z_faces", {6, 4, 3}, path.string()), gas.velocity_z_faces());
  EXPECT_EQ(h5::read_doubles(group.id(), "velocity_x_faces", {5, 4, 4}, path.string()), gas.velocity_x_faces());
  EXPECT_EQ(h5::read_doubles(group.id(), "velocity_y_faces", {5, 5, 3}, path.string()), gas.velocity_y_faces());
  const std::vector<double> vc = h5::read_doubles(group.id(), "velocity_cell", {5, 4, 3, 3}, path.string());
  EXPECT_DOUBLE_EQ(vc[3 * gas.grid().cell(1, 2, 3) + 2], gas.cell_velocity(1, 2, 3).z());
  EXPECT_EQ(h5::read_int64_attribute(group.id(), "cells_y", path.string()), 4);
  std::filesystem::remove(path);
}
