// The floor a collision-checked grasp planner cannot go under, as a program of its own: read
// an OBJ file with tinyobjloader and build FCL's BVHModel<RSS> of it, then exit. Run in a
// fresh process beside grasp-plan (bench/floor_bench.py), it prices process start, the
// read and the tree, the work every plan of that mesh has to do (issue 17). Nothing of the
// planner is used. Prints the triangle count; exit code 1 on an unreadable file.
// With --process-heap it first sets the heap as grasp-plan sets its own
// (apps/process_heap.h): the floor under the same allocator, so that a ratio to it prices
// the planner's work and not the heap policy.
// Usage: mesh_floor [--process-heap] MESH.obj
#include <fcl/fcl.h>
#define TINYOBJLOADER_IMPLEMENTATION  // as geometry/obj_import.cc compiles it
#include <tiny_obj_loader.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <vector>

#include "apps/process_heap.h"

int main(int argc, char** argv) {
  const bool process_heap = argc == 3 && std::strcmp(argv[1], "--process-heap") == 0;
  if (argc != 2 && !process_heap) {
    std::cerr << "usage: mesh_floor [--process-heap] MESH.obj\n";
    return 2;
  }
  if (process_heap) grasp::io::ConfigureProcessHeap();
  const char* path = argv[argc - 1];
  std::ifstream in(path, std::ios::binary);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  if (!in || !tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr, true)) {
    std::cerr << "mesh_floor: " << path << ": cannot read: " << err << "\n";
    return 1;
  }
  std::vector<fcl::Vector3d> vertices;
  for (std::size_t i = 0; i + 2 < attrib.vertices.size(); i += 3) {
    vertices.emplace_back(attrib.vertices[i], attrib.vertices[i + 1], attrib.vertices[i + 2]);
  }
  std::vector<fcl::Triangle> triangles;
  for (const tinyobj::shape_t& shape : shapes) {
    const std::vector<tinyobj::index_t>& index = shape.mesh.indices;
    for (std::size_t i = 0; i + 2 < index.size(); i += 3) {
      triangles.emplace_back(index[i].vertex_index, index[i + 1].vertex_index, index[i + 2].vertex_index);
    }
  }
  fcl::BVHModel<fcl::RSSd> bvh;
  bvh.beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  bvh.addSubModel(vertices, triangles);
  bvh.endModel();
  std::printf("%d\n", bvh.num_tris);
  return 0;
}
