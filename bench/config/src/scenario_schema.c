/*
 * scenario_schema.c - the libcyaml schema of a scenario file (the raw form
 * of scenario_internal.h), for the loader (scenario.c) and set.c
 * (schemas.h).
 */
#include "scenario_internal.h"
#include "schemas.h"

#define REQ CYAML_FLAG_POINTER
#define OPT (CYAML_FLAG_POINTER | CYAML_FLAG_OPTIONAL)

static const cyaml_schema_field_t k_q[] = {
    CYAML_FIELD_FLOAT("value", CYAML_FLAG_DEFAULT, raw_q_t, value),
    CYAML_FIELD_STRING_PTR("unit", CYAML_FLAG_POINTER, raw_q_t, unit, 1, 15), CYAML_FIELD_END};
#define Q(key, flags, st, m) CYAML_FIELD_MAPPING_PTR(key, flags, st, m, k_q)
#define STR(key, flags, st, m, max) CYAML_FIELD_STRING_PTR(key, flags, st, m, 0, max)

static const cyaml_schema_value_t k_number = {CYAML_VALUE_FLOAT(CYAML_FLAG_DEFAULT, double)};
static const cyaml_schema_value_t k_string = {
    CYAML_VALUE_STRING(CYAML_FLAG_POINTER, char, 0, SCN_ID_MAX - 1)};

static const cyaml_schema_field_t k_cur[] = {
    CYAML_FIELD_MAPPING("depth", CYAML_FLAG_DEFAULT, raw_cur_t, depth, k_q),
    CYAML_FIELD_MAPPING("north", CYAML_FLAG_DEFAULT, raw_cur_t, north, k_q),
    CYAML_FIELD_MAPPING("east", CYAML_FLAG_DEFAULT, raw_cur_t, east, k_q), CYAML_FIELD_END};
static const cyaml_schema_value_t k_cur_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_cur_t, k_cur)};

static const cyaml_schema_field_t k_env[] = {
    Q("density", OPT, raw_env_t, density), Q("seabed", OPT, raw_env_t, seabed),
    CYAML_FIELD_SEQUENCE("current", OPT, raw_env_t, current, &k_cur_entry, 0, SCN_MAX_CURRENT),
    STR("water", OPT, raw_env_t, water, SCN_PATH_MAX - 1), CYAML_FIELD_END};

static const cyaml_schema_field_t k_init[] = {
    Q("depth", REQ, raw_init_t, depth), Q("ballast", REQ, raw_init_t, ballast),
    Q("shifter", OPT, raw_init_t, shifter), STR("start", OPT, raw_init_t, start, 31),
    CYAML_FIELD_END};

static const cyaml_strval_t k_kinds[] = {
    {"reference", SCN_CTRL_REFERENCE}, {"external", SCN_CTRL_EXTERNAL}, {"none", SCN_CTRL_NONE}};
static const cyaml_strval_t k_missions[] = {{"glide", SCN_MISSION_GLIDE},
                                            {"thruster", SCN_MISSION_THRUSTER},
                                            {"hybrid", SCN_MISSION_HYBRID}};
static const cyaml_strval_t k_actions[] = {
    {"fault_on", SCN_ACT_FAULT_ON},       {"fault_off", SCN_ACT_FAULT_OFF},
    {"mission", SCN_ACT_MISSION},         {"set", SCN_ACT_SET},
    {"power_on", SCN_ACT_POWER_ON},       {"power_off", SCN_ACT_POWER_OFF},
    {"set_voltage", SCN_ACT_SET_VOLTAGE}, {"set_current_limit", SCN_ACT_SET_CURRENT_LIMIT},
    {"brownout", SCN_ACT_BROWNOUT}};
static const cyaml_strval_t k_check_kinds[] = {
    {"always", SCN_CHECK_ALWAYS}, {"eventually", SCN_CHECK_EVENTUALLY},
    {"at_end", SCN_CHECK_AT_END}, {"max", SCN_CHECK_MAX},
    {"min", SCN_CHECK_MIN},       {"time_between", SCN_CHECK_TIME_BETWEEN}};
static const cyaml_strval_t k_expects[] = {{"pass", SCN_EXPECT_PASS}, {"fail", SCN_EXPECT_FAIL}};
static const cyaml_strval_t k_clocks[] = {{"lockstep", SCN_CLOCK_LOCKSTEP},
                                          {"realtime", SCN_CLOCK_REALTIME}};
#define ENUM(key, flags, st, m, tab)                                                               \
  CYAML_FIELD_ENUM(key, (flags) | CYAML_FLAG_STRICT, st, m, tab, CYAML_ARRAY_LEN(tab))

static const cyaml_schema_field_t k_ctrl[] = {
    ENUM("kind", CYAML_FLAG_DEFAULT, raw_ctrl_t, kind, k_kinds),
    ENUM("mission", CYAML_FLAG_OPTIONAL, raw_ctrl_t, mission, k_missions),
    STR("args", OPT, raw_ctrl_t, args, SCN_TEXT_MAX - 1),
    STR("interface", OPT, raw_ctrl_t, interface, SCN_ID_MAX - 1), CYAML_FIELD_END};

static const cyaml_schema_field_t k_psu[] = {
    STR("description", REQ, raw_psu_t, description, SCN_PATH_MAX - 1),
    Q("voltage", REQ, raw_psu_t, voltage),
    Q("current_limit", REQ, raw_psu_t, current_limit),
    Q("board_min_voltage", OPT, raw_psu_t, board_min_voltage),
    Q("read_period", OPT, raw_psu_t, read_period),
    CYAML_FIELD_END};
static const cyaml_schema_field_t k_instr[] = {
    CYAML_FIELD_MAPPING_PTR("power_supply", OPT, raw_instr_t, power_supply, k_psu),
    CYAML_FIELD_END};

static const cyaml_schema_field_t k_ev[] = {
    Q("at", OPT, raw_ev_t, at),
    STR("when", OPT, raw_ev_t, when, SCN_TEXT_MAX - 1),
    ENUM("action", CYAML_FLAG_DEFAULT, raw_ev_t, action, k_actions),
    STR("fault", OPT, raw_ev_t, fault, SCN_ID_MAX - 1),
    STR("command", OPT, raw_ev_t, command, SCN_TEXT_MAX - 1),
    CYAML_FIELD_IGNORE("params", CYAML_FLAG_OPTIONAL), /* read from pass 1 */
    CYAML_FIELD_END};
static const cyaml_schema_value_t k_ev_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_ev_t, k_ev)};

static const cyaml_schema_field_t k_check[] = {
    STR("id", REQ, raw_check_t, id, SCN_ID_MAX - 1),
    STR("description", OPT, raw_check_t, description, SCN_TEXT_MAX - 1),
    ENUM("kind", CYAML_FLAG_DEFAULT, raw_check_t, kind, k_check_kinds),
    STR("signal", OPT, raw_check_t, signal, SCN_ID_MAX - 1),
    CYAML_FIELD_SEQUENCE("band", OPT, raw_check_t, band, &k_number, 2, 2),
    Q("within", OPT, raw_check_t, within),
    CYAML_FIELD_SEQUENCE("window", OPT, raw_check_t, window, &k_string, 2, 2),
    STR("from_event", OPT, raw_check_t, from_event, SCN_TEXT_MAX - 1),
    STR("to_event", OPT, raw_check_t, to_event, SCN_TEXT_MAX - 1),
    Q("limit", OPT, raw_check_t, limit),
    STR("unit", OPT, raw_check_t, unit, 15),
    CYAML_FIELD_SEQUENCE("requirements", OPT, raw_check_t, requirements, &k_string, 0,
                         SCN_MAX_CHECK_REQS),
    CYAML_FIELD_END};
static const cyaml_schema_value_t k_check_entry = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_DEFAULT, raw_check_t, k_check)};

static const cyaml_schema_field_t k_rt[] = {STR("max_overruns", OPT, raw_rt_t, max_overruns, 31),
                                            Q("max_latency", OPT, raw_rt_t, max_latency),
                                            CYAML_FIELD_END};

static const cyaml_schema_field_t k_top[] = {
    STR("format", REQ, raw_t, format, 16),
    STR("id", REQ, raw_t, id, SCN_ID_MAX - 1),
    STR("title", REQ, raw_t, title, SCN_TEXT_MAX - 1),
    CYAML_FIELD_SEQUENCE("requirements", OPT, raw_t, requirements, &k_string, 0, SCN_MAX_REQS),
    CYAML_FIELD_SEQUENCE("tags", OPT, raw_t, tags, &k_string, 0, SCN_MAX_TAGS),
    ENUM("expect", CYAML_FLAG_DEFAULT, raw_t, expect, k_expects),
    STR("vehicle", REQ, raw_t, vehicle, SCN_PATH_MAX - 1),
    CYAML_FIELD_MAPPING("environment", CYAML_FLAG_DEFAULT, raw_t, environment, k_env),
    CYAML_FIELD_MAPPING("initial", CYAML_FLAG_DEFAULT, raw_t, initial, k_init),
    ENUM("clock", CYAML_FLAG_DEFAULT, raw_t, clock, k_clocks),
    Q("duration", REQ, raw_t, duration),
    CYAML_FIELD_INT("seed", CYAML_FLAG_OPTIONAL, raw_t, seed),
    CYAML_FIELD_MAPPING_PTR("realtime", OPT, raw_t, realtime, k_rt),
    CYAML_FIELD_MAPPING("controller", CYAML_FLAG_DEFAULT, raw_t, controller, k_ctrl),
    CYAML_FIELD_MAPPING_PTR("instruments", OPT, raw_t, instruments, k_instr),
    CYAML_FIELD_SEQUENCE("timeline", OPT, raw_t, timeline, &k_ev_entry, 0, SCN_MAX_EVENTS),
    CYAML_FIELD_SEQUENCE("checks", REQ, raw_t, checks, &k_check_entry, 1, SCN_MAX_CHECKS),
    CYAML_FIELD_END};

static const cyaml_schema_value_t k_schema = {
    CYAML_VALUE_MAPPING(CYAML_FLAG_POINTER, raw_t, k_top)};

const cyaml_schema_value_t *bench_scenario_schema(void) {
  return &k_schema;
}

const char *bench_scenario_check_kind(int k) {
  return k_check_kinds[k].str;
}
