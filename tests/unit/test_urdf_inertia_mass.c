/* URDF inertia consistent with the mass (issue 12 finding 8): a link with
 * mass 0 and a non-zero inertia was accepted; an inertia whose principal
 * moment needs a radius of gyration beyond IG_URDF_GYRATION_MAX_M is not a
 * link's. The triangle inequality / positive semi-definiteness is checked
 * too (also covered in test_urdf_errors). Each refusal names the file, the
 * <inertia> element and its line. */
#include "models/urdf/ig_urdf.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <string.h>

#define HEAD "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n"
#define JOINT                                                                                             \
    "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>"                  \
    "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>"                                         \
    "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n"
#define TAIL "</robot>\n"

static ig_urdf_robot g_out;

static ig_status parse_link(const char *mass, const char *inertia, ig_urdf_error *err)
{
    static char text[2048];
    snprintf(text, sizeof text,
             HEAD JOINT "  <link name=\"l1\">\n    <inertial>\n      <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n"
                        "      <mass value=\"%s\"/>\n      <inertia %s/>\n    </inertial>\n  </link>\n" TAIL,
             mass, inertia);
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "t";
    memset(err, 0, sizeof *err);
    return ig_urdf_parse_mem(text, strlen(text), "case.urdf", &opt, &g_out, err);
}

static void refused(const char *mass, const char *inertia, const char *msg_part)
{
    ig_urdf_error err;
    const ig_status st = parse_link(mass, inertia, &err);
    IG_CHECK_EQ_INT(st, IG_E_FORMAT);
    IG_CHECK_STR(err.file, "case.urdf");
    IG_CHECK_STR(err.element, "inertia");
    IG_CHECK_EQ_U(err.line, 9u); /* the <inertia> line */
    IG_CHECK_MSG(strstr(err.message, msg_part) != NULL, err.message);
}

static void test_massless_link_with_inertia_refused(void)
{
    refused("0", "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"", "mass 0 kg");
    refused("0", "ixx=\"0\" ixy=\"0.001\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"", "consistent with the mass");
}

static void test_inertia_too_large_for_the_mass_refused(void)
{
    /* 1 kg with 200 kg m^2: radius of gyration 14 m */
    refused("1", "ixx=\"200\" ixy=\"0\" ixz=\"0\" iyy=\"200\" iyz=\"0\" izz=\"200\"", "radius of gyration");
}

static void test_triangle_inequality_refused(void)
{
    refused("1", "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.05\"", "triangle inequality");
}

static void test_consistent_inertials_accepted(void)
{
    ig_urdf_error err;
    IG_CHECK_EQ_INT(parse_link("1", "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"", &err), IG_OK);
    /* a point mass (inertia 0) is physical */
    IG_CHECK_EQ_INT(parse_link("2", "ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"", &err), IG_OK);
    /* at the bound: 1 kg, 100 kg m^2 (k = 10 m) */
    IG_CHECK_EQ_INT(parse_link("1", "ixx=\"100\" ixy=\"0\" ixz=\"0\" iyy=\"100\" iyz=\"0\" izz=\"100\"", &err), IG_OK);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_massless_link_with_inertia_refused);
    IG_RUN(test_inertia_too_large_for_the_mass_refused);
    IG_RUN(test_triangle_inequality_refused);
    IG_RUN(test_consistent_inertials_accepted);
    return ig_test_finish();
}
