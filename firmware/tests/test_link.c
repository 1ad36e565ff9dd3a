/* The MAVLink link: framing, commands, parameters, the EEPROM store and bad input. Frames
 * are built and checked here byte by byte with a CRC written in this file (CRC-16/MCRF4XX,
 * MAVLink's X.25, and the CRC extras of common.xml), not with the generated library. */
#include <math.h>
#include <string.h>

#include "ddc_test.h"
#include "link/ddc_link.h"
#include "tests.h"

/* ---- a fake board ---------------------------------------------------------------------- */
static uint8_t tx[8192];
static uint16_t tx_len;
static uint16_t tx_room = 1000;
static uint8_t eeprom[256];
static int eeprom_busy_every; /* > 0: every n-th write finds the EEPROM busy */
static int eeprom_writes;

static void fake_write(const uint8_t *buf, uint16_t n)
{
    CHECK(n <= tx_room);
    if ((size_t)tx_len + n <= sizeof tx) {
        memcpy(tx + tx_len, buf, n);
        tx_len = (uint16_t)(tx_len + n);
    }
    tx_room = (uint16_t)(tx_room - n);
}
static uint16_t fake_room(void) { return tx_room; }
static uint8_t fake_eeprom_read(uint16_t addr) { return addr < sizeof eeprom ? eeprom[addr] : 0xFFu; }
static uint8_t fake_eeprom_write(uint16_t addr, uint8_t v)
{
    ++eeprom_writes;
    if (eeprom_busy_every > 0 && eeprom_writes % eeprom_busy_every == 0) {
        return 0;
    }
    if (addr < sizeof eeprom) {
        eeprom[addr] = v;
    }
    return 1;
}
static const ddc_link_io_t io = {fake_write, fake_room, fake_eeprom_read, fake_eeprom_write};

static const ddc_param_def_t defs[] = {
    {"K_S", 0.4f, 0.0f, 5.0f},
    {"K_THETA", 0.7f, 0.0f, 10.0f},
    {"WHEEL_RADIUS", 0.019f, 0.005f, 0.1f},
};
static const ddc_param_def_t other_defs[] = {
    {"K_S", 0.4f, 0.0f, 5.0f},
    {"K_OMEGA", 0.7f, 0.0f, 10.0f},
    {"WHEEL_RADIUS", 0.019f, 0.005f, 0.1f},
};
#define N_DEFS 3u

static void reset_board(void)
{
    tx_len = 0;
    tx_room = 1000;
    memset(eeprom, 0xFF, sizeof eeprom);
    eeprom_busy_every = 0;
    eeprom_writes = 0;
}

/* ---- frames, by hand ------------------------------------------------------------------- */
static uint16_t crc_x25(uint16_t crc, uint8_t b)
{
    int i;
    crc ^= b;
    for (i = 0; i < 8; ++i) {
        crc = (crc & 1u) ? (uint16_t)((crc >> 1) ^ 0x8408u) : (uint16_t)(crc >> 1);
    }
    return crc;
}

/* CRC extras of common.xml for the messages used here */
static int crc_extra(uint32_t id)
{
    switch (id) {
    case 0: return 50;     /* HEARTBEAT */
    case 20: return 214;   /* PARAM_REQUEST_READ */
    case 21: return 159;   /* PARAM_REQUEST_LIST */
    case 22: return 220;   /* PARAM_VALUE */
    case 23: return 168;   /* PARAM_SET */
    case 30: return 39;    /* ATTITUDE */
    case 32: return 185;   /* LOCAL_POSITION_NED */
    case 76: return 152;   /* COMMAND_LONG */
    case 77: return 143;   /* COMMAND_ACK */
    case 250: return 49;   /* DEBUG_VECT */
    case 252: return 44;   /* NAMED_VALUE_INT */
    default: return -1;
    }
}

/* A MAVLink 2 frame from system 255 (a ground station) into out; returns its length. */
static uint16_t frame(uint8_t *out, uint32_t id, const uint8_t *payload, uint8_t len)
{
    uint16_t crc = 0xFFFFu;
    uint16_t i;
    uint8_t seq = 7;
    out[0] = 0xFD;
    out[1] = len;
    out[2] = 0;
    out[3] = 0;
    out[4] = seq;
    out[5] = 255;
    out[6] = 190;
    out[7] = (uint8_t)(id & 0xFFu);
    out[8] = (uint8_t)((id >> 8) & 0xFFu);
    out[9] = (uint8_t)(id >> 16);
    memcpy(out + 10, payload, len);
    for (i = 1; i < 10u + len; ++i) {
        crc = crc_x25(crc, out[i]);
    }
    crc = crc_x25(crc, (uint8_t)crc_extra(id));
    out[10 + len] = (uint8_t)(crc & 0xFFu);
    out[11 + len] = (uint8_t)(crc >> 8);
    return (uint16_t)(12u + len);
}

static void put_f(uint8_t *p, float v) { memcpy(p, &v, 4); }
static float get_f(const uint8_t *p)
{
    float v;
    memcpy(&v, p, 4);
    return v;
}

/* COMMAND_LONG: param1..7 at 0..27, command at 28, target system 30, component 31 */
static uint16_t command(uint8_t *out, uint16_t cmd, uint8_t target, const float p[7])
{
    uint8_t pl[33];
    int i;
    memset(pl, 0, sizeof pl);
    for (i = 0; i < 7; ++i) {
        put_f(pl + 4 * i, p[i]);
    }
    pl[28] = (uint8_t)(cmd & 0xFFu);
    pl[29] = (uint8_t)(cmd >> 8);
    pl[30] = target;
    pl[31] = 1;
    return frame(out, 76, pl, sizeof pl);
}

/* PARAM_SET: value at 0, target system 4, component 5, name 6..21, type 22 */
static uint16_t param_set(uint8_t *out, const char *name, float value)
{
    uint8_t pl[23];
    memset(pl, 0, sizeof pl);
    put_f(pl, value);
    pl[4] = 1;
    pl[5] = 1;
    strncpy((char *)pl + 6, name, 16);
    pl[22] = 9;
    return frame(out, 23, pl, sizeof pl);
}

/* A frame found in the transmitted bytes, its payload zero-padded back to full length. */
typedef struct {
    uint32_t id;
    uint8_t len;
    uint8_t payload[64];
} out_frame_t;

/* Split tx[] into frames, checking each one's CRC; returns how many (-1: broken stream). */
static int parse_tx(out_frame_t *frames, int max)
{
    uint16_t at = 0;
    int n = 0;
    while (at < tx_len) {
        uint8_t len;
        uint32_t id;
        uint16_t crc = 0xFFFFu;
        uint16_t i;
        if (tx[at] != 0xFD || at + 12u > tx_len) {
            return -1;
        }
        len = tx[at + 1];
        id = (uint32_t)tx[at + 7] | ((uint32_t)tx[at + 8] << 8) | ((uint32_t)tx[at + 9] << 16);
        if (at + 12u + len > tx_len || crc_extra(id) < 0 || tx[at + 5] != 1 || tx[at + 6] != 1) {
            return -1;
        }
        for (i = 1; i < 10u + len; ++i) {
            crc = crc_x25(crc, tx[at + i]);
        }
        crc = crc_x25(crc, (uint8_t)crc_extra(id));
        if (tx[at + 10 + len] != (crc & 0xFFu) || tx[at + 11 + len] != (crc >> 8)) {
            return -1;
        }
        if (n < max) {
            frames[n].id = id;
            frames[n].len = len;
            memset(frames[n].payload, 0, sizeof frames[n].payload);
            memcpy(frames[n].payload, tx + at + 10, len);
        }
        ++n;
        at = (uint16_t)(at + 12u + len);
    }
    return n;
}

static const out_frame_t *find(const out_frame_t *f, int n, uint32_t id)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (f[i].id == id) {
            return &f[i];
        }
    }
    return NULL;
}

static ddc_link_telemetry_t still(void)
{
    ddc_link_telemetry_t t;
    memset(&t, 0, sizeof t);
    return t;
}

static float values[N_DEFS];

/* ---- the cases ------------------------------------------------------------------------- */
void test_link_store_blank_and_roundtrip(void)
{
    ddc_link_t link;
    ddc_link_telemetry_t t = still();
    uint8_t buf[64];
    uint16_t n, i, crc, size;
    int calls = 0;

    reset_board();
    CHECK(ddc_link_init(&link, &io, defs, N_DEFS, values) == DDC_LINK_STORE_BLANK);
    CHECK(values[0] == 0.4f && values[1] == 0.7f && values[2] == 0.019f);
    n = param_set(buf, "K_THETA", 1.25f);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == (DDC_LINK_EV_PARAMS | DDC_LINK_EV_COMMAND));
    CHECK(values[1] == 1.25f);
    /* one byte per call, every third write busy: the image gets there in the end */
    eeprom_busy_every = 3;
    while (!ddc_link_store_synced(&link) && calls < 200) {
        tx_len = 0;
        tx_room = 1000;
        ddc_link_telemetry(&link, &t);
        ++calls;
    }
    CHECK(ddc_link_store_synced(&link));
    /* the image, from the layout in ddc_link.h: 'd' 'd' 1 3, three floats, CRC over those
     * 16 bytes and the NUL-terminated names */
    size = ddc_link_store_size(N_DEFS);
    CHECK(size == 4 + 12 + 2);
    CHECK(eeprom[0] == 'd' && eeprom[1] == 'd' && eeprom[2] == 1 && eeprom[3] == 3);
    CHECK(get_f(eeprom + 4) == 0.4f && get_f(eeprom + 8) == 1.25f && get_f(eeprom + 12) == 0.019f);
    crc = 0xFFFFu;
    for (i = 0; i < 16; ++i) {
        crc = crc_x25(crc, eeprom[i]);
    }
    for (i = 0; i < N_DEFS; ++i) {
        const char *c = defs[i].name;
        do {
            crc = crc_x25(crc, (uint8_t)*c);
        } while (*c++ != '\0');
    }
    CHECK(eeprom[16] == (crc & 0xFFu) && eeprom[17] == (crc >> 8));
    CHECK(eeprom[18] == 0xFF); /* nothing beyond the image */
    /* power cycle: the values come back */
    values[1] = 0.0f;
    CHECK(ddc_link_init(&link, &io, defs, N_DEFS, values) == DDC_LINK_STORE_LOADED);
    CHECK(values[1] == 1.25f);
    CHECK(ddc_link_store_synced(&link));
}

void test_link_store_corrupt_gives_defaults(void)
{
    ddc_link_t link;
    ddc_link_telemetry_t t = still();
    uint8_t good[18];
    uint8_t buf[64];
    uint16_t n, i, crc;
    int k;

    reset_board();
    ddc_link_init(&link, &io, defs, N_DEFS, values);
    n = param_set(buf, "K_S", 2.0f);
    ddc_link_input(&link, buf, n);
    for (k = 0; k < 100 && !ddc_link_store_synced(&link); ++k) {
        tx_len = 0;
        tx_room = 1000;
        ddc_link_telemetry(&link, &t);
    }
    memcpy(good, eeprom, sizeof good);
    /* each single corruption: a value bit, the version, the count, the CRC */
    {
        static const uint16_t at[] = {5, 2, 3, 17};
        for (k = 0; k < 4; ++k) {
            memcpy(eeprom, good, sizeof good);
            eeprom[at[k]] ^= 0x10u;
            CHECK(ddc_link_init(&link, &io, defs, N_DEFS, values) == DDC_LINK_STORE_INVALID);
            CHECK(values[0] == 0.4f);
        }
    }
    /* another sketch's table (same count, other names) */
    memcpy(eeprom, good, sizeof good);
    CHECK(ddc_link_init(&link, &io, other_defs, N_DEFS, values) == DDC_LINK_STORE_INVALID);
    CHECK(values[0] == 0.4f);
    /* a valid CRC over a value out of its range (K_S = 9 > 5) */
    memcpy(eeprom, good, sizeof good);
    put_f(eeprom + 4, 9.0f);
    crc = 0xFFFFu;
    for (i = 0; i < 16; ++i) {
        crc = crc_x25(crc, eeprom[i]);
    }
    for (i = 0; i < N_DEFS; ++i) {
        const char *c = defs[i].name;
        do {
            crc = crc_x25(crc, (uint8_t)*c);
        } while (*c++ != '\0');
    }
    eeprom[16] = (uint8_t)(crc & 0xFFu);
    eeprom[17] = (uint8_t)(crc >> 8);
    CHECK(ddc_link_init(&link, &io, defs, N_DEFS, values) == DDC_LINK_STORE_INVALID);
    CHECK(values[0] == 0.4f);
    /* and the intact image loads */
    memcpy(eeprom, good, sizeof good);
    CHECK(ddc_link_init(&link, &io, defs, N_DEFS, values) == DDC_LINK_STORE_LOADED);
    CHECK(values[0] == 2.0f);
}

void test_link_commands(void)
{
    ddc_link_t link;
    ddc_link_telemetry_t t = still();
    uint8_t buf[64];
    uint16_t n;
    out_frame_t f[16];
    const out_frame_t *ack;
    float p[7] = {1.0f, 0, 0, 0, 0, 0, 0};
    int m;

    reset_board();
    ddc_link_init(&link, &io, defs, N_DEFS, values);
    n = command(buf, 400, 1, p); /* arm: start */
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == (DDC_LINK_EV_START | DDC_LINK_EV_COMMAND));
    tx_len = 0;
    ddc_link_telemetry(&link, &t);
    m = parse_tx(f, 16);
    CHECK(m > 0);
    ack = find(f, m, 77);
    CHECK(ack != NULL);
    if (ack != NULL) { /* COMMAND_ACK: command at 0, result at 2 */
        CHECK(ack->payload[0] == (400 & 0xFF) && ack->payload[1] == (400 >> 8));
        CHECK(ack->payload[2] == 0);
    }
    p[0] = 0.0f; /* disarm: stop */
    n = command(buf, 400, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == (DDC_LINK_EV_STOP | DDC_LINK_EV_COMMAND));
    p[0] = 0.5f; /* neither: denied, nothing happens */
    n = command(buf, 400, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == 0);
    tx_len = 0;
    tx_room = 1000;
    ddc_link_telemetry(&link, &t);
    m = parse_tx(f, 16);
    ack = find(f, m, 77);
    CHECK(ack != NULL && ack->payload[2] == 2); /* MAV_RESULT_DENIED */
    /* a waypoint at north 1 m, east -2 m, heading 90 degrees (NED, clockwise): the
     * firmware's frame has y to the left and counter-clockwise angles: (1, 2, -pi/2) */
    memset(p, 0, sizeof p);
    p[3] = 90.0f;
    p[4] = 1.0f;
    p[5] = -2.0f;
    n = command(buf, 16, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == (DDC_LINK_EV_GOAL | DDC_LINK_EV_COMMAND));
    CHECK_CLOSE(link.goal[0], 1.0, 1e-6, 0);
    CHECK_CLOSE(link.goal[1], 2.0, 1e-6, 0);
    CHECK_CLOSE(link.goal[2], -M_PI_D / 2, 1e-6, 0);
    /* no heading */
    p[3] = NAN;
    n = command(buf, 16, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) & DDC_LINK_EV_GOAL);
    CHECK(isnan(link.goal[2]));
    /* a goal that is not a number, or 1 km away: refused, the goal kept */
    p[4] = NAN;
    n = command(buf, 16, 1, p);
    ddc_link_input(&link, buf, n);
    p[4] = 1000.0f;
    n = command(buf, 16, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == 0);
    CHECK_CLOSE(link.goal[0], 1.0, 1e-6, 0);
    /* an unknown command: unsupported; a start for system 7: not ours, ignored */
    n = command(buf, 511, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == 0);
    tx_len = 0;
    tx_room = 1000;
    ddc_link_telemetry(&link, &t);
    m = parse_tx(f, 16);
    ack = find(f, m, 77);
    CHECK(ack != NULL && ack->payload[2] == 3); /* MAV_RESULT_UNSUPPORTED */
    p[0] = 1.0f;
    n = command(buf, 400, 7, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == 0);
}

void test_link_bad_input(void)
{
    ddc_link_t link;
    uint8_t buf[80];
    uint8_t noise[4096];
    uint16_t n, i;
    uint32_t x = 12345u;
    float p[7] = {1.0f, 0, 0, 0, 0, 0, 0};

    reset_board();
    ddc_link_init(&link, &io, defs, N_DEFS, values);
    /* a start with one payload bit flipped: CRC fails, nothing happens */
    n = command(buf, 400, 1, p);
    buf[12] ^= 0x01u;
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == 0);
    CHECK(link.rx_dropped >= 1);
    /* a frame cut short, then a good one: the good one still counts */
    n = command(buf, 400, 1, p);
    ddc_link_input(&link, buf, 20);
    ddc_link_input(&link, buf, n);
    /* the cut frame swallowed the start of the good one, whose CRC then fails; the next
     * good frame is parsed */
    ddc_link_take_events(&link);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == (DDC_LINK_EV_START | DDC_LINK_EV_COMMAND));
    /* a header announcing 200 payload bytes (more than any message of ours): dropped */
    buf[1] = 200;
    ddc_link_input(&link, buf, 10);
    n = command(buf, 400, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) & DDC_LINK_EV_START);
    /* 4 KB of noise, start bytes included: no event, no value changed */
    for (i = 0; i < sizeof noise; ++i) {
        x = x * 1103515245u + 12345u;
        noise[i] = (uint8_t)(x >> 16);
        if (i % 97 == 0) {
            noise[i] = 0xFD;
        }
    }
    ddc_link_input(&link, noise, sizeof noise);
    CHECK(ddc_link_take_events(&link) == 0);
    CHECK(values[0] == 0.4f && values[1] == 0.7f && values[2] == 0.019f);
    /* and the link still works */
    n = command(buf, 400, 1, p);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) & DDC_LINK_EV_START);
}

void test_link_params(void)
{
    ddc_link_t link;
    ddc_link_telemetry_t t = still();
    uint8_t buf[64];
    uint8_t pl[2] = {1, 1};
    uint16_t n;
    out_frame_t f[32];
    const out_frame_t *pv;
    int m, k, seen = 0;

    reset_board();
    ddc_link_init(&link, &io, defs, N_DEFS, values);
    /* out of range, not a number, unknown: refused */
    n = param_set(buf, "K_S", 6.0f);
    ddc_link_input(&link, buf, n);
    CHECK(values[0] == 0.4f);
    CHECK(ddc_link_take_events(&link) == 0);
    tx_len = 0;
    ddc_link_telemetry(&link, &t);
    m = parse_tx(f, 32);
    pv = find(f, m, 22); /* PARAM_VALUE: value 0, count 4, index 6, name 8 */
    CHECK(pv != NULL && get_f(pv->payload) == 0.4f && pv->payload[6] == 0);
    CHECK(pv != NULL && strncmp((const char *)pv->payload + 8, "K_S", 16) == 0);
    n = param_set(buf, "K_S", NAN);
    ddc_link_input(&link, buf, n);
    CHECK(values[0] == 0.4f);
    n = param_set(buf, "K_SS", 1.0f);
    ddc_link_input(&link, buf, n);
    CHECK(ddc_link_take_events(&link) == 0);
    CHECK(ddc_link_param_index(&link, "K_SS") == -1);
    CHECK(ddc_link_param_index(&link, "WHEEL_RADIUS") == 2);
    /* a 16-character name is not NUL-terminated on the wire and must not match a prefix */
    n = param_set(buf, "WHEEL_RADIUSXXXX", 0.02f);
    ddc_link_input(&link, buf, n);
    CHECK(values[2] == 0.019f);
    tx_len = 0; /* the answer to the NaN (K_S still 0.4) goes out */
    tx_room = 1000;
    ddc_link_telemetry(&link, &t);
    m = parse_tx(f, 32);
    pv = find(f, m, 22);
    CHECK(pv != NULL && get_f(pv->payload) == 0.4f && pv->payload[6] == 0);
    /* the whole list, one per step, indices 0..2 of 3 */
    n = frame(buf, 21, pl, 2);
    ddc_link_input(&link, buf, n);
    for (k = 0; k < 5; ++k) {
        int j;
        tx_len = 0;
        tx_room = 1000;
        ddc_link_telemetry(&link, &t);
        m = parse_tx(f, 32);
        CHECK(m > 0);
        for (j = 0; j < m && j < 32; ++j) {
            if (f[j].id == 22) {
                CHECK(f[j].payload[4] == 3 && f[j].payload[6] == seen);
                CHECK(get_f(f[j].payload) == defs[seen].def);
                ++seen;
            }
        }
    }
    CHECK(seen == 3);
}

void test_link_telemetry_frames(void)
{
    ddc_link_t link;
    ddc_link_telemetry_t t = still();
    out_frame_t f[16];
    const out_frame_t *q;
    int m, k;

    reset_board();
    ddc_link_init(&link, &io, defs, N_DEFS, values);
    t.time_ms = 1234;
    t.x = 0.5f;
    t.y = 0.25f;
    t.theta = 0.5f;
    t.v = 0.1f;
    t.omega = 0.2f;
    t.ticks[0] = 100;
    t.ticks[1] = -3;
    t.pwm[0] = 120;
    t.pwm[1] = -45;
    t.ir_mv = 1500;
    t.faults = 0x104;
    t.mode = 2;
    t.state = DDC_LINK_DRIVING;
    tx_len = 0;
    ddc_link_telemetry(&link, &t);
    m = parse_tx(f, 16);
    CHECK(m == 6); /* heartbeat, position, attitude, two vectors, faults */
    q = find(f, m, 0); /* HEARTBEAT: custom_mode 0, type 4, autopilot 5, base 6, status 7 */
    CHECK(q != NULL && q->payload[0] == 2 && q->payload[1] == DDC_LINK_DRIVING);
    CHECK(q != NULL && q->payload[4] == 10 && q->payload[5] == 0);
    CHECK(q != NULL && q->payload[6] == (128 | 1) && q->payload[7] == 4);
    q = find(f, m, 32); /* LOCAL_POSITION_NED: time, x, y, z, vx, vy, vz */
    CHECK(q != NULL);
    if (q != NULL) {
        CHECK(get_f(q->payload + 4) == 0.5f && get_f(q->payload + 8) == -0.25f);
        CHECK_CLOSE(get_f(q->payload + 16), 0.1 * cos(0.5), 1e-6, 0);
        CHECK_CLOSE(get_f(q->payload + 20), -0.1 * sin(0.5), 1e-6, 0);
    }
    q = find(f, m, 30); /* ATTITUDE: yaw at 12, yawspeed at 24 */
    CHECK(q != NULL && get_f(q->payload + 12) == -0.5f && get_f(q->payload + 24) == -0.2f);
    q = find(f, m, 250); /* DEBUG_VECT: time 0, x 8, y 12, z 16, name 20 */
    CHECK(q != NULL && strcmp((const char *)q->payload + 20, "ticks") == 0);
    CHECK(q != NULL && get_f(q->payload + 8) == 100.0f && get_f(q->payload + 12) == -3.0f);
    CHECK(q != NULL && get_f(q->payload + 16) == 1500.0f);
    q = find(f, m, 252); /* NAMED_VALUE_INT: time 0, value 4, name 8 */
    CHECK(q != NULL && q->payload[4] == 0x04 && q->payload[5] == 0x01);
    /* little room: only whole frames go out, the rest waits or is skipped */
    for (k = 0; k < 5; ++k) {
        tx_len = 0;
        tx_room = 45;
        ddc_link_telemetry(&link, &t);
        CHECK(parse_tx(f, 16) >= 0);
        CHECK(tx_len <= 45);
    }
    /* no room: nothing */
    tx_len = 0;
    tx_room = 0;
    ddc_link_telemetry(&link, &t);
    CHECK(tx_len == 0);
}
