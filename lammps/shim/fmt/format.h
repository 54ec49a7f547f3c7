#pragma once
// The three {fmt} names Debian's installed LAMMPS headers refer to (its library bundles fmt v7,
// whose headers are not installed). Declarations only: sempp's LAMMPS styles never instantiate
// the formatting templates; they pass messages as std::string to the non-template overloads
// (Error::all(file, line, std::string), utils::logmesg(lmp, std::string)).
namespace fmt {
inline namespace v7_lmp {

template <typename Char>
class basic_string_view;
using string_view = basic_string_view<char>;

class format_args;

template <typename... Args, typename S, typename... Values>
format_args make_args_checked(const S& format, const Values&... values);

}  // namespace v7_lmp
}  // namespace fmt
