/* Unit tests of the EDS/DCF reader (host/canopen/co_eds_read) and the bench file's CANopen
 * sections (host/files/canopen_file): the shipped data/eds/ files read back equal to the
 * dictionaries they were written from; CiA 306 numbers (hex, octal, decimal, $NODEID+); a DCF's
 * NodeID, Baudrate and ParameterValues; malformed files refused naming file, line and key; PDO
 * maps checked against a dictionary (not mappable, access, size, missing). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/bench/drive_if.h"
#include "host/canopen/co_eds_read.h"
#include "host/canopen/co_net.h"
#include "host/canopen/co_sim_cia402.h"
#include "host/canopen/co_sim_drives.h"
#include "host/canopen/co_sim_source.h"
#include "host/files/canopen_file.h"
#include "host/files/cycle_file.h"

static char tmp_path[64];

static const char *write_tmp(const char *ext, const char *text)
{
    snprintf(tmp_path, sizeof tmp_path, "/tmp/test_co_eds_read_%ld.%s", (long)getpid(), ext);
    FILE *f = fopen(tmp_path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return tmp_path;
}

static co_eds_access_t access_of(co_access_t a)
{
    return a == CO_RO ? CO_EDS_RO : a == CO_RW ? CO_EDS_RW : a == CO_WO ? CO_EDS_WO : CO_EDS_CONST;
}

/* Every entry of the node's dictionary is in the file with its type, access, mapping and value,
 * and the file has no other object. */
static void check_equal(const co_slave_t *node, const char *file)
{
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/eds/%s", hevlab_data_dir(), file);
    co_eds_t e;
    int rc = co_eds_read(path, &e, err, sizeof err);
    if (rc)
        fail_msg("%s", err);
    assert_int_equal(e.count, node->od.count);
    for (size_t i = 0; i < node->od.count; i++) {
        const co_od_entry_t *x = &node->od.entry[i];
        const co_eds_obj_t *o = co_eds_find(&e, x->index, x->sub);
        if (!o)
            fail_msg("%s: 0x%04X sub %u missing", file, x->index, x->sub);
        assert_int_equal(o->data_type, (uint16_t)x->type);
        assert_int_equal(o->access, access_of(x->access));
        assert_int_equal(o->pdo_mapping, x->mappable);
        assert_string_equal(o->name, x->name);
        if (x->type == CO_T_STRING) {
            assert_string_equal(o->def.text, x->str);
        } else {
            int64_t v = 0;
            assert_true(co_eds_value(o, node->node_id, &v));
            /* 0x6076 is the bench file's: the EDS says 0 (read it by SDO) */
            if (x->index != 0x6076)
                assert_int_equal((uint32_t)v, x->value);
        }
    }
    assert_false(e.dcf);
    co_eds_free(&e);
}

static void test_shipped_eds_equal_dictionaries(void **state)
{
    (void)state;
    static co_sim_cia402_t d;
    static co_sim_source_t s;
    char err[256];
    drive_if_t none = drive_if_idle("eds");
    cia402_scale_t sc = {.rated_torque_nm = 0.0f,
                         .velocity_unit_radps = CO_SIM_VELOCITY_UNIT_RADPS,
                         .increments_per_rev = CO_SIM_INCREMENTS_PER_REV};
    assert_int_equal(
        co_sim_cia402_init(&d, NULL, CO_NODE_DM, "hevlab PMSM drive", &none, &sc, err, sizeof err),
        0);
    check_equal(&d.node, "hevlab_pmsm_drive.eds");
    assert_int_equal(co_sim_cia402_init(&d, NULL, CO_NODE_DYNO, "hevlab DC dyno drive", &none, &sc,
                                        err, sizeof err),
                     0);
    check_equal(&d.node, "hevlab_dyno_drive.eds");
    bench_meter_t meter = {0};
    assert_int_equal(co_sim_source_init(&s, NULL, CO_NODE_SOURCE, &meter, err, sizeof err), 0);
    check_equal(&s.node, "hevlab_dc_source.eds");
}

#define HEAD                                                                                       \
    "[FileInfo]\nFileName=t.eds\n[DeviceInfo]\nProductName=T drive\nVendorName=T\n"                \
    "[MandatoryObjects]\nSupportedObjects=1\n1=0x1000\n"                                           \
    "[1000]\nParameterName=Device type\nObjectType=0x7\nDataType=0x0007\nAccessType=ro\n"          \
    "DefaultValue=0x00020192\nPDOMapping=0\n"

static void test_numbers_and_nodeid(void **state)
{
    (void)state;
    const char *p = write_tmp("eds", HEAD "[1800]\nParameterName=TPDO1\nObjectType=0x9\n"
                                          "SubNumber=3\n"
                                          "[1800sub0]\nParameterName=n\nDataType=0x0005\n"
                                          "AccessType=ro\nDefaultValue=2\n"
                                          "[1800sub1]\nParameterName=COB\nDataType=0x0007\n"
                                          "AccessType=rw\nDefaultValue=$NODEID+0x180\n"
                                          "[1800sub2]\nParameterName=tt\nDataType=0x0005\n"
                                          "AccessType=rw\nDefaultValue=0377\n"
                                          "[2000]\nParameterName=Offset\nDataType=0x0003\n"
                                          "AccessType=rww\nPDOMapping=1\nDefaultValue=-300\n"
                                          "LowLimit=-1000\nHighLimit=1000\n"
                                          "[2001]\nParameterName=Rev\nDataType=0x0007\n"
                                          "AccessType=rw\nDefaultValue=0x10+$nodeid\n");
    co_eds_t e;
    char err[512];
    int rc = co_eds_read(p, &e, err, sizeof err);
    if (rc)
        fail_msg("%s", err);
    assert_string_equal(e.product_name, "T drive");
    int64_t v = 0;
    const co_eds_obj_t *o = co_eds_find(&e, 0x1800, 1);
    assert_non_null(o);
    assert_true(co_eds_value(o, 5, &v));
    assert_int_equal(v, 0x185);
    assert_true(co_eds_value(co_eds_find(&e, 0x1800, 2), 5, &v));
    assert_int_equal(v, 255); /* octal 0377 */
    assert_int_equal(co_eds_find(&e, 0x1800, 0)->sub_number, 3);
    assert_string_equal(co_eds_find(&e, 0x1800, 0)->name, "n");
    o = co_eds_find(&e, 0x2000, 0);
    assert_true(co_eds_value(o, 5, &v));
    assert_int_equal(v, -300);
    assert_true(o->pdo_mapping);
    assert_int_equal(o->access, CO_EDS_RWW);
    assert_true(co_eds_writable(o->access) && co_eds_readable(o->access));
    assert_int_equal(o->low.number, -1000);
    assert_true(co_eds_value(co_eds_find(&e, 0x2001, 0), 7, &v));
    assert_int_equal(v, 0x17);
    assert_null(co_eds_find(&e, 0x1800, 3));
    co_eds_free(&e);
    remove(p);
}

static void test_dcf(void **state)
{
    (void)state;
    const char *p =
        write_tmp("dcf", HEAD "[DeviceComissioning]\nNodeID=0x06\nBaudrate=500\nNodeName=dyno\n"
                              "[6076]\nParameterName=Motor rated torque\nDataType=0x0007\n"
                              "AccessType=ro\nDefaultValue=0\nParameterValue=150000\n");
    co_eds_t e;
    char err[512];
    int rc = co_eds_read(p, &e, err, sizeof err);
    if (rc)
        fail_msg("%s", err);
    assert_true(e.dcf);
    assert_int_equal(e.node_id, 6);
    assert_int_equal(e.baudrate_kbps, 500);
    int64_t v = 0;
    assert_true(co_eds_value(co_eds_find(&e, 0x6076, 0), e.node_id, &v));
    assert_int_equal(v, 150000); /* ParameterValue over DefaultValue */
    co_eds_free(&e);
    remove(p);
}

/* A malformed file: refused with FILE:LINE and the words of want. */
static void refused(const char *text, int line, const char *want)
{
    const char *p = write_tmp("eds", text);
    co_eds_t e;
    char err[512] = "";
    if (co_eds_read(p, &e, err, sizeof err) != -1)
        fail_msg("accepted: %s", text);
    char at[96];
    if (line > 0)
        snprintf(at, sizeof at, "%s:%d: ", p, line);
    else
        snprintf(at, sizeof at, "%s: ", p);
    if (strncmp(err, at, strlen(at)) || !strstr(err, want))
        fail_msg("got '%s', want '%s...%s'", err, at, want);
    remove(p);
}

static void test_malformed(void **state)
{
    (void)state;
    /* HEAD is lines 1-15 */
    refused(HEAD "[6071]\nParameterName=T\nDataType=0x0003\nAccessType=rx\n", 19,
            "[6071] AccessType = 'rx' is not ro, wo, rw, rwr, rww or const");
    refused(HEAD "[6071]\nParameterName=T\nDataType=0x0031\n", 18,
            "[6071] DataType = '0x0031' is not a CiA 301 data type");
    refused(HEAD "[6071]\nParameterName=T\nDataType=0x0003\nAccessType=rw\nPDOMapping=2\n", 20,
            "[6071] PDOMapping = '2' is not 0 or 1");
    refused(HEAD "[6071]\nParameterName=T\nDataType=0x0005\nAccessType=rw\nDefaultValue=256\n", 20,
            "object 0x6071 sub 0: DefaultValue = 256 is outside its data type 0x0005");
    refused(HEAD "[6071]\nParameterName=T\nDataType=0x0003\nAccessType=rw\nDefaultValue=0x1g\n", 20,
            "DefaultValue = '0x1g' is not a number");
    refused(HEAD "[6071]\nParameterName=T\nDataType=0x0003\nDefaultValue=1\n", 17,
            "object 0x6071 sub 0 has no AccessType");
    refused(HEAD "[6071subz]\nParameterName=T\n", 17, "[6071subz] is not an object section");
    refused(HEAD "[1018]\nParameterName=Identity\nObjectType=0x9\nSubNumber=3\n"
                 "[1018sub0]\nParameterName=n\nDataType=0x0005\nAccessType=ro\n",
            17, "object 0x1018: SubNumber = 3 but the file has 1 sub-objects");
    refused(HEAD "[OptionalObjects]\nSupportedObjects=1\n1=0x6071\n", 18,
            "object 0x6071 is listed in [OptionalObjects] but has no section [6071]");
    refused(HEAD "[OptionalObjects]\nSupportedObjects=2\n1=0x1000\n", 17,
            "[OptionalObjects] SupportedObjects = 2 but 1 objects are listed");
    refused(HEAD "[DeviceComissioning]\nNodeID=128\n", 17,
            "[DeviceComissioning] NodeID = '128' is not 1 to 127");
    refused(HEAD "[1000]\nDataType=0x0007\n", 17, "duplicate key 'DataType' in [1000]");
    refused(HEAD "[2000]\nParameterName=x\nObjectType=0x8\nCompactSubObj=3\n", 19,
            "CompactSubObj is not supported");
    refused("[FileInfo]\nFileName=x\n", 0, "no object sections");
    refused("[2000]\nParameterName=x\nDataType=0x0005\nAccessType=ro\n", 0,
            "no device type object [1000]");
}

/* The shipped EDS files against PDO maps: not mappable, access, size, missing objects. */
static void test_map_checks(void **state)
{
    (void)state;
    char path[512], err[512], why[256];
    snprintf(path, sizeof path, "%s/eds/hevlab_pmsm_drive.eds", hevlab_data_dir());
    co_eds_t e;
    assert_int_equal(co_eds_read(path, &e, err, sizeof err), 0);
    canopen_pdo_map_t m = {1, {{0x6076, 0, 32}}};
    assert_int_equal(co_net_check_map(&e, CO_NET_DM, true, &m, why, sizeof why), -1);
    assert_string_equal(why, "object 0x6076 is not PDO-mappable");
    m = (canopen_pdo_map_t){1, {{0x6041, 0, 16}}};
    assert_int_equal(co_net_check_map(&e, CO_NET_DM, false, &m, why, sizeof why), -1);
    assert_string_equal(why, "object 0x6041 is not writable: it cannot go in an RPDO");
    m = (canopen_pdo_map_t){1, {{0x6071, 0, 32}}};
    assert_int_equal(co_net_check_map(&e, CO_NET_DM, false, &m, why, sizeof why), -1);
    assert_string_equal(why, "object 0x6071 has 16 bits, not 32");
    m = (canopen_pdo_map_t){1, {{0x6078, 0, 16}}};
    assert_int_equal(co_net_check_map(&e, CO_NET_DM, true, &m, why, sizeof why), -1);
    assert_string_equal(why, "object 0x6078 is not in the dictionary");
    m = (canopen_pdo_map_t){3, {{0x6064, 0, 32}, {0x606C, 0, 32}, {0x6041, 0, 16}}};
    assert_int_equal(co_net_check_map(&e, CO_NET_DM, true, &m, why, sizeof why), -1);
    assert_string_equal(why, "10 bytes mapped: a PDO carries 8 at most");
    for (uint8_t k = 1; k <= 3; k++) {
        assert_int_equal(
            co_net_check_map(&e, CO_NET_DM, false, co_pdo_drive_rpdo(k), why, sizeof why), 0);
        assert_int_equal(
            co_net_check_map(&e, CO_NET_DM, true, co_pdo_drive_tpdo(k), why, sizeof why), 0);
        /* and the same against the built-in dictionary (no EDS named) */
        assert_int_equal(
            co_net_check_map(NULL, CO_NET_DM, true, co_pdo_drive_tpdo(k), why, sizeof why), 0);
    }
    co_eds_free(&e);
}

/* A bench file's CANopen sections: loaded, and refused with FILE:LINE and the key. */
static void test_bench_sections(void **state)
{
    (void)state;
    char err[1024];
    co_net_t n;
    const char *p = write_tmp("ini", "[canopen]\nmaster_id = 100\n[canopen.dm]\nnode_id = 5\n"
                                     "tpdo1 = 0x606C, 0x6041 0x6077\nrpdo2 = 0x2100 0x60B2\n"
                                     "rpdo3 = 0x60E0 0x60E1 0x6060\nrated_torque_nm = 60\n"
                                     "velocity_unit_rpm = 0.01\n[canopen.source]\nnode_id = 0x7\n"
                                     "tpdo1 = 0x20040020 0x2000 0x2001\n");
    int rc = canopen_file_load(p, &n, err, sizeof err);
    if (rc)
        fail_msg("%s", err);
    assert_int_equal(n.master_id, 100);
    assert_int_equal(n.node[CO_NET_DM].id, 5);
    assert_int_equal(n.node[CO_NET_DYNO].id, 2);
    assert_int_equal(n.node[CO_NET_SOURCE].id, 7);
    assert_int_equal(n.node[CO_NET_DM].tpdo[0].entry[0].index, 0x606C);
    assert_int_equal(n.node[CO_NET_DM].tpdo[0].entry[0].bits, 32);
    assert_int_equal(n.node[CO_NET_DM].rpdo[1].count, 2);
    assert_int_equal(n.node[CO_NET_SOURCE].tpdo[0].entry[0].bits, 32);
    assert_true(n.node[CO_NET_DM].rated_torque_nm == 60.0);
    assert_true(n.node[CO_NET_DM].velocity_unit_radps > 0.0010471 &&
                n.node[CO_NET_DM].velocity_unit_radps < 0.0010472);
    assert_true(n.node[CO_NET_DYNO].rated_torque_nm == 0.0); /* read by SDO */
    remove(p);

    static const struct {
        const char *text;
        int line;
        const char *want;
    } bad[] = {
        {"[canopen.dm]\nnode_id = 128\n", 2, "[canopen.dm] node_id must be a node id 1 to 127"},
        {"[canopen.dm]\nnode_id = 2\n", 2, "[canopen.dm] node_id 2 is also [canopen.dyno]'s"},
        {"[canopen]\nmaster_id = 3\n", 0, "[canopen.source] node id 3 is the master's"},
        {"[canopen.dm]\ntpdo1 = 0x6041 0x6076\n", 2,
         "[canopen.dm] tpdo1: hevlab's simulated node: object 0x6076 is not PDO-mappable"},
        {"[canopen.dm]\nrpdo1 = 0x6040 0x6071 0x60FF 0x6072\n", 2,
         "rpdo1: hevlab's simulated node: object 0x6072 is not in the dictionary"},
        {"[canopen.dm]\ntpdo2 = 0x6064 zz\n", 2, "[canopen.dm] tpdo2: 'zz' is not an object"},
        {"[canopen.dm]\nrpdo1 = 0x6071 0x60FF\n", 0, "the controlword 0x6040 must be in rpdo1"},
        {"[canopen.dyno]\nrpdo2 = 0x60B2 0x6040\n", 0,
         "object 0x6040 is mapped in more than one RPDO"},
        {"[canopen.dm]\ntpdo3 = off\n", 0, "the statusword 0x6041 must be in tpdo3"},
        {"[canopen.source]\ntpdo2 = 0x2002\n", 0,
         "object 0x2003 (the energy meter) must be in tpdo1 or tpdo2"},
        {"[canopen.dm]\neds = /nonexistent/x.eds\n", 0, "/nonexistent/x.eds: cannot open"},
        {"[canopen.dm]\neds = hevlab_dc_source.eds\n", 2,
         "hevlab_dc_source.eds: device type 0x1000 = 0x00000000 is not a CiA 402 drive"},
        {"[canopen.dm]\ndcf = hevlab_pmsm_drive.eds\n", 2,
         "has no [DeviceComissioning]: an EDS, not a DCF"},
        {"[canopen.dm]\neds = hevlab_pmsm_drive.eds\ntpdo1 = 0x6041 0x6077 0x6076\n", 3,
         "tpdo1: " /* the EDS path follows */},
        {"[canopen.dm]\nvelocity_unit_rpm = 0\n", 2, "velocity_unit_rpm"},
        {"[canopen.dm]\nbogus = 1\n", 2, "unknown key 'bogus' in [canopen.dm]"},
        {"[canopen.dm]\ntpdo1_cob = 0x701\n", 2,
         "[canopen.dm] tpdo1_cob must be a PDO COB-id 0x181 to 0x57F or 0x680 to 0x6DF, not "
         "'0x701'"},
        {"[canopen.dm]\nrpdo1_cob = 0x180\n", 2, "rpdo1_cob must be a PDO COB-id"},
        {"[canopen.dm]\nrpdo1_cob = 0x6E0\n", 2, "rpdo1_cob must be a PDO COB-id"},
        {"[canopen.dm]\nrpdo1_cob = 0x2x1\n", 2, "rpdo1_cob must be a PDO COB-id"},
        {"[canopen.dm]\nrpdo1_cob = -0x201\n", 2, "rpdo1_cob must be a PDO COB-id"},
        {"[canopen.dm]\nrpdo1_cob = 0x\n", 2, "rpdo1_cob must be a PDO COB-id"},
        {"[canopen.source]\ntpdo3_cob = 0x390\n", 2, "unknown key 'tpdo3_cob' in [canopen.source]"},
        /* 0x182 is the dyno's TPDO1 by the predefined set */
        {"[canopen.dm]\ntpdo2_cob = 0x182\n", 2,
         "PDO COB-ids: dyno TPDO1 0x182 is also dm TPDO2's"},
        {"[canopen.dm]\nrpdo1_cob = 0x6A0\n[canopen.dyno]\nrpdo1_cob = 0x6A0\n", 4,
         "PDO COB-ids: dyno RPDO1 0x6A0 is also dm RPDO1's"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        p = write_tmp("ini", bad[i].text);
        char at[96];
        if (bad[i].line > 0)
            snprintf(at, sizeof at, "%s:%d: ", p, bad[i].line);
        else
            snprintf(at, sizeof at, "%s: ", p);
        rc = canopen_file_load(p, &n, err, sizeof err);
        if (rc != -1 || strncmp(err, at, strlen(at)) || !strstr(err, bad[i].want))
            fail_msg("case %zu: rc %d, got '%s', want '%s...%s'", i, rc, err, at, bad[i].want);
        remove(p);
    }
}

/* A DCF named for a node: its NodeID and its ParameterValue of 0x6076 are used. */
static void test_bench_dcf(void **state)
{
    (void)state;
    char dcf[128], err[1024], text[512];
    snprintf(dcf, sizeof dcf, "/tmp/test_co_eds_read_%ld_dyno.dcf", (long)getpid());
    FILE *f = fopen(dcf, "w");
    assert_non_null(f);
    fputs(HEAD "[DeviceComissioning]\nNodeID=9\nBaudrate=500\n"
               "[6076]\nParameterName=Motor rated torque\nDataType=0x0007\nAccessType=ro\n"
               "DefaultValue=0\nParameterValue=95000\n",
          f);
    fclose(f);
    snprintf(text, sizeof text, "[canopen.dyno]\ndcf = %s\ntpdo1 = 0x6041 0x6077 0x606C\n", dcf);
    const char *p = write_tmp("ini", text);
    co_net_t n;
    int rc = canopen_file_load(p, &n, err, sizeof err);
    /* the DCF's dictionary has no 0x6041: the maps are checked against it */
    assert_int_equal(rc, -1);
    if (!strstr(err, ".ini: [canopen.dyno] rpdo1: ") ||
        !strstr(err, "dyno.dcf: object 0x6040 is not in the dictionary"))
        fail_msg("%s", err);
    snprintf(text, sizeof text, "[canopen.dyno]\ndcf = %s\n", dcf);
    p = write_tmp("ini", text);
    rc = canopen_file_load(p, &n, err, sizeof err);
    assert_int_equal(rc, -1); /* the default maps need 0x6041 ... too */
    /* a DCF with the whole drive dictionary: the shipped EDS plus [DeviceComissioning] */
    char eds[512];
    snprintf(eds, sizeof eds, "%s/eds/hevlab_dyno_drive.eds", hevlab_data_dir());
    FILE *in = fopen(eds, "r");
    f = fopen(dcf, "w");
    assert_non_null(in);
    assert_non_null(f);
    char line[512];
    while (fgets(line, sizeof line, in)) {
        fputs(line, f);
        if (!strcmp(line, "ParameterName=Motor rated torque\n"))
            fputs("ParameterValue=95000\n", f);
    }
    fputs("[DeviceComissioning]\nNodeID=9\nBaudrate=500\n", f);
    fclose(in);
    fclose(f);
    rc = canopen_file_load(p, &n, err, sizeof err);
    if (rc)
        fail_msg("%s", err);
    assert_int_equal(n.node[CO_NET_DYNO].id, 9);
    assert_true(n.node[CO_NET_DYNO].rated_torque_nm == 95.0);
    assert_true(n.node[CO_NET_DYNO].dcf && n.node[CO_NET_DYNO].has_device_type);
    assert_int_equal(n.node[CO_NET_DYNO].device_type, 0x00020192u);
    /* the bench file's node_id wins over the DCF's */
    snprintf(text, sizeof text, "[canopen.dyno]\nnode_id = 12\ndcf = %s\n", dcf);
    p = write_tmp("ini", text);
    assert_int_equal(canopen_file_load(p, &n, err, sizeof err), 0);
    assert_int_equal(n.node[CO_NET_DYNO].id, 12);
    remove(p);
    remove(dcf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shipped_eds_equal_dictionaries),
        cmocka_unit_test(test_numbers_and_nodeid),
        cmocka_unit_test(test_dcf),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_map_checks),
        cmocka_unit_test(test_bench_sections),
        cmocka_unit_test(test_bench_dcf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
