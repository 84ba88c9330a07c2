// Must not compile: the service and HTTP targets see no JSON library
// (server/CMakeLists.txt, floatarm_without_json). tests/CMakeLists.txt
// builds this with their settings and expects the compiler to refuse it.
#include <nlohmann/json.hpp>

int main() { return nlohmann::json::parse("1").get<int>(); }
