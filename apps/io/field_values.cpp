/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "io/field_values.h"

#include <pcl/PCLPointField.h>

#include <cstdio>
#include <cstring>

namespace {
template <typename T>
T
valueAt (const std::uint8_t* value)
{
  T v;
  std::memcpy (&v, value, sizeof (T));
  return (v);
}
} // namespace

void
fan_mesh_tools::appendValueText (std::uint8_t datatype,
                                 const std::uint8_t* value,
                                 std::string& out)
{
  char text[40];
  switch (datatype) {
  case pcl::PCLPointField::INT8:
    std::snprintf (text, sizeof (text), "%d", valueAt<std::int8_t> (value));
    break;
  case pcl::PCLPointField::UINT8:
    std::snprintf (text, sizeof (text), "%u", valueAt<std::uint8_t> (value));
    break;
  case pcl::PCLPointField::INT16:
    std::snprintf (text, sizeof (text), "%d", valueAt<std::int16_t> (value));
    break;
  case pcl::PCLPointField::UINT16:
    std::snprintf (text, sizeof (text), "%u", valueAt<std::uint16_t> (value));
    break;
  case pcl::PCLPointField::INT32:
    std::snprintf (text, sizeof (text), "%d", valueAt<std::int32_t> (value));
    break;
  case pcl::PCLPointField::UINT32:
    std::snprintf (text, sizeof (text), "%u", valueAt<std::uint32_t> (value));
    break;
  case pcl::PCLPointField::INT64:
    std::snprintf (text,
                   sizeof (text),
                   "%lld",
                   static_cast<long long> (valueAt<std::int64_t> (value)));
    break;
  case pcl::PCLPointField::UINT64:
    std::snprintf (text,
                   sizeof (text),
                   "%llu",
                   static_cast<unsigned long long> (valueAt<std::uint64_t> (value)));
    break;
  case pcl::PCLPointField::BOOL:
    std::snprintf (
        text, sizeof (text), "%u", valueAt<std::uint8_t> (value) != 0 ? 1u : 0u);
    break;
  case pcl::PCLPointField::FLOAT32:
    std::snprintf (text, sizeof (text), "%.9g", valueAt<float> (value));
    break;
  default:
    std::snprintf (text, sizeof (text), "%.17g", valueAt<double> (value));
    break;
  }
  out += text;
}

fan_mesh_tools::TypeNames
fan_mesh_tools::typeNamesOf (std::uint8_t datatype)
{
  switch (datatype) {
  case pcl::PCLPointField::INT8:
    return {"char", "char"};
  case pcl::PCLPointField::UINT8:
    return {"uchar", "unsigned_char"};
  case pcl::PCLPointField::BOOL:
    return {"uchar", "unsigned_char"};
  case pcl::PCLPointField::INT16:
    return {"short", "short"};
  case pcl::PCLPointField::UINT16:
    return {"ushort", "unsigned_short"};
  case pcl::PCLPointField::INT32:
    return {"int", "int"};
  case pcl::PCLPointField::UINT32:
    return {"uint", "unsigned_int"};
  case pcl::PCLPointField::FLOAT32:
    return {"float", "float"};
  case pcl::PCLPointField::INT64:
    return {nullptr, "vtktypeint64"};
  case pcl::PCLPointField::UINT64:
    return {nullptr, "vtktypeuint64"};
  case pcl::PCLPointField::FLOAT64:
    return {"double", "double"};
  default:
    return {nullptr, nullptr};
  }
}

void
fan_mesh_tools::appendValueBytes (const std::uint8_t* value,
                                  std::size_t size,
                                  bool big_endian,
                                  std::string& out)
{
  const bool host_big_endian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;
  if (big_endian == host_big_endian)
    out.append (reinterpret_cast<const char*> (value), size);
  else
    for (std::size_t b = size; b-- > 0;)
      out.push_back (static_cast<char> (value[b]));
}
