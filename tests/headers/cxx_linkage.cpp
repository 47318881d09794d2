// The headers give C++ callers C linkage: this program links against the C
// library only if every name it calls is declared extern "C".
#include <marschner/marschner.h>

#include <cstdio>

int main()
{
    marschner_params_t params;
    if (MARSCHNER_PARAMS_INIT(&params) != MARSCHNER_SUCCESS) return 1;
    marschner_model_t *model = nullptr;
    marschner_result_t rc = marschner_model_create(&params, &model);
    if (rc != MARSCHNER_SUCCESS) {
        std::printf("FAIL: marschner_model_create: %s\n", marschner_result_message(rc));
        return 1;
    }
    double rgb[3];
    rc = marschner_eval_angles(model, 0.1, 0.0, -0.1, 1.0, rgb, nullptr);
    marschner_model_destroy(model);
    if (rc != MARSCHNER_SUCCESS) {
        std::printf("FAIL: marschner_eval_angles: %s\n", marschner_result_name(rc));
        return 1;
    }
    if (marschner_version_number() != MARSCHNER_VERSION_NUMBER) {
        std::printf("FAIL: loaded library %s, header %s\n", marschner_version_string(),
                    MARSCHNER_VERSION_STRING);
        return 1;
    }
    std::printf("C++ caller linked through extern \"C\": S = (%g, %g, %g)\n", rgb[0], rgb[1],
                rgb[2]);
    return 0;
}
