// Placeholder translation unit until the tuning backends land (issue 4).
namespace lcform::tuning {
int tuning_library_version() { return 0; }
}  // namespace lcform::tuning
