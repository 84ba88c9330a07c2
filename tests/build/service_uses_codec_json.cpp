// Must not compile: the codec's JSON-level headers are not on the service's
// include path (only floatarm_codec_json has them); tests/CMakeLists.txt
// builds this with the service's settings and expects the include to fail.
#include "floatarm/server/codec/json_scenario.hpp"

int main() { return 0; }
