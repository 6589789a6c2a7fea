// The reader a result-file harness fuzzes (fuzz_result_file.cpp): the one line compiled once per
// harness, so the reader table and its headers compile once for all of them.
namespace jumpopt::fuzz {
extern const char* const kReaderName;
const char* const kReaderName = JUMPOPT_FUZZ_READER;
}  // namespace jumpopt::fuzz
