#pragma once
// Airway meshes on disk, in world millimetres: STL and OBJ in via assimp, PLY in by our own reader (ASCII and
// binary); PLY out (binary, indexed, shared vertices, so a watertight surface stays watertight by index).
#include <string>

#include "sim/triangle_mesh.h"

namespace ddvnb {

// Loads an STL, OBJ or PLY file (by its extension; other formats are refused): every mesh of the file into one, welds vertices at identical positions (STL repeats them per face)
// and checks it (no faces, non-finite vertices, unreadable file: Error naming the path).
TriangleMesh LoadMesh(const std::string& path);
// Throws Error naming the path unless `bytes` start with a PLY header whose element counts the data after it can
// hold (every element at least its scalars and its lists' counts), so that no reader is sized by a count the file
// cannot back.
void CheckPlyHeader(const std::string& bytes, const std::string& path);

// The vertices and faces of a PLY file's bytes (ASCII or binary, either byte order; polygons split into fans),
// as they are: not welded, not checked. Malformed data is an Error naming the path.
TriangleMesh ParsePly(const std::string& bytes, const std::string& path);

// The same for STL: a binary one's triangle count must give the file's size; else it must be ASCII ("solid").
void CheckStlHeader(const std::string& bytes, const std::string& path);

// Binary STL (a triangle soup, as segmentation tools export surfaces), written atomically.
void SaveStl(const TriangleMesh& mesh, const std::string& path);

// Binary little-endian PLY, written atomically.
void SavePly(const TriangleMesh& mesh, const std::string& path);

// Merges vertices with bit-identical positions and drops faces that become degenerate.
void WeldVertices(TriangleMesh* mesh);

}  // namespace ddvnb
