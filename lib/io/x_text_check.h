// A token check of DirectX .X text files before assimp reads them. assimp's X parser reads every
// count and index as an unsigned 32-bit number and skips what does not fit: a negative face index
// drops the corner, a count of 2^32 + n reads as n, and a SkinWeights count lowered by two reads
// the list shifted, all without a word. This check walks the file as assimp's tokenizer does and
// refuses those, so no later check has to guess what the file meant.
#pragma once

#include <string>
#include <string_view>

namespace deepcap {

// True when `contents` starts with the 16-byte header of a text .X file ("xof 0303txt 0032").
bool IsTextXFile(std::string_view contents);

// Checks a text .X file's data objects (assimp's grammar: members end in ';', array elements are
// separated by ',' and the array ends in ';'):
//  - Mesh and MeshNormals: the vertex (normal) count matches the vectors that follow, the face
//    count the faces, each face's corner count (at least 3) its indices, and every index is below
//    the vertex (normal) count;
//  - MeshTextureCoords: the count matches the coordinates;
//  - SkinWeights: nWeights matches both the vertex index list and the weight list, the indices
//    are below the enclosing Mesh's vertex count, and a 4x4 offset matrix follows;
//  - FrameTransformMatrix: 16 values; AnimationKey: a key type 0..4, the key count matches the
//    keys, each key has the value count its type needs (4, 3, 3, 16, 16) and that many values;
//    AnimTicksPerSecond: one count of at least 1.
// Counts and indices are integers in 0..4294967295 (no sign, no wrap-around), values finite
// numbers within single precision. Braces must balance and nest at most 1000 deep. Templates and
// other objects are skipped by their braces, as assimp skips them. Linear in the file size.
// Throws Error "NAME:LINE: expected ..., found '...'".
void CheckXText(const std::string& name, std::string_view contents);

// When `path` is a text .X file, reads it and runs CheckXText. Binary and compressed .X files
// ("bin ", "tzip", "bzip") and other formats are left to assimp.
void CheckXFileBeforeImport(const std::string& path);

}  // namespace deepcap
