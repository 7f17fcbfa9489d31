#include "core/ParticleFrames.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "core/BuildInfo.hpp"

namespace repose {

namespace {
const char* const root = "/particles/all";
}

ParticleRows::ParticleRows(const HostParticles& all) {
  std::vector<std::int64_t> gids(all.n);
  for (int i = 0; i < all.n; ++i) gids[i] = all.gid(i);
  std::sort(gids.begin(), gids.end());
  for (std::size_t r = 0; r < gids.size(); ++r) row_of_[gids[r]] = r;
}

void ParticleRows::place(const HostParticles& mine, std::vector<int>& order, std::vector<hsize_t>& rows) const {
  order.resize(mine.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return mine.gid(a) < mine.gid(b); });
  rows.clear();
  for (int i : order) rows.push_back(row_of_.at(mine.gid(i)));
}

ParticleFrames::ParticleFrames(Hdf5File& out, const Box& box, const HostParticles& all) : n_(all.n), rows_(all) {
  out.group("/h5md");
  out.attribute("/h5md", "version", std::vector<std::int64_t>{1, 1});
  out.group("/h5md/author");
  out.attribute("/h5md/author", "name", std::string("Repose user"));
  out.group("/h5md/creator");
  out.attribute("/h5md/creator", "name", std::string("Repose"));
  out.attribute("/h5md/creator", "version", build_info().version);
  out.group(std::string(root) + "/box");
  out.attribute(std::string(root) + "/box", "dimension", std::vector<std::int64_t>{3});
  out.attribute(std::string(root) + "/box", "boundary", std::vector<std::string>{"periodic", "periodic", "none"});
  // z is not a boundary (a free top): its edge is the box's, 0 unless a scene sets one.
  out.write(std::string(root) + "/box/edges", std::vector<double>{box.length(0), box.length(1), box.length(2)}, {3});
  // H5MD has no origin for the box; the lower corner, for `repose export --lammps-dump`.
  out.write(std::string(root) + "/box/lo", std::vector<double>{box.lo[0], box.lo[1], box.lo[2]}, {3});
  std::vector<int> order;
  std::vector<hsize_t> rows;
  rows_.place(all, order, rows);
  std::vector<std::int64_t> id, species;
  std::vector<double> radius;
  for (int i : order) { id.push_back(all.gid(i)); species.push_back(all.flag(i)); radius.push_back(all.radius(i)); }
  const hsize_t n = hsize_t(all.n);
  out.write(std::string(root) + "/id", id, {n});
  out.write(std::string(root) + "/species", species, {n});  // 0 flowing, 1 frozen (base)
  out.write(std::string(root) + "/radius", radius, {n});
}

void ParticleFrames::append(Hdf5File& out, const HostParticles& mine, long step, double time) {
  std::vector<int> order;
  std::vector<hsize_t> rows;
  rows_.place(mine, order, rows);
  std::vector<double> x, v;
  std::vector<std::int64_t> image;
  for (int i : order)
    for (int d = 0; d < 3; ++d) {
      x.push_back(mine.x(i, d));
      v.push_back(mine.v(i, d));
      image.push_back(d < 2 ? mine.image(i, d) : 0);
    }
  const std::string base(root);
  for (const char* element : {"position", "velocity", "image"}) {
    out.append_frame(base + "/" + element + "/step", std::vector<std::int64_t>{step}, {});
    out.append_frame(base + "/" + element + "/time", std::vector<double>{time}, {});
  }
  out.append_frame_rows(base + "/position/value", x, rows, rows_.total(), 3);
  out.append_frame_rows(base + "/velocity/value", v, rows, rows_.total(), 3);
  out.append_frame_rows(base + "/image/value", image, rows, rows_.total(), 3);
  steps_.push_back(step);
  times_.push_back(time);
}

std::string particle_xdmf(const std::string& h5name, const ParticleFrames& frames, const std::string& extra) {
  const int n = frames.particles();
  const std::size_t nf = frames.steps().size();
  std::ostringstream o;
  o.precision(17);
  auto frame_item = [&](std::size_t k, const char* element) {
    o << "        <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " 3\" NumberType=\"Float\" Precision=\"8\">\n"
      << "          <DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 0 1 1 1 1 " << n << " 3</DataItem>\n"
      << "          <DataItem Dimensions=\"" << nf << " " << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5name
      << ":/particles/all/" << element << "/value</DataItem>\n        </DataItem>\n";
  };
  o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n  <Domain>\n"
    << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < nf; ++k) {
    o << "     <Grid Name=\"step_" << frames.steps()[k] << "\" GridType=\"Uniform\">\n"
      << "      <Time Value=\"" << frames.times()[k] << "\"/>\n"
      << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
      << "      <Geometry GeometryType=\"XYZ\">\n";
    frame_item(k, "position");
    o << "      </Geometry>\n      <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n";
    frame_item(k, "velocity");
    o << "      </Attribute>\n";
    for (const char* scalar : {"radius", "species", "id"})
      o << "      <Attribute Name=\"" << scalar << "\" AttributeType=\"Scalar\" Center=\"Node\">\n        <DataItem Dimensions=\"" << n
        << "\" NumberType=\"" << (std::string(scalar) == "radius" ? "Float\" Precision=\"8" : "Int\" Precision=\"8") << "\" Format=\"HDF\">"
        << h5name << ":/particles/all/" << scalar << "</DataItem>\n      </Attribute>\n";
    o << "     </Grid>\n";
  }
  o << "    </Grid>\n" << extra << "  </Domain>\n</Xdmf>\n";
  return o.str();
}

}  // namespace repose
