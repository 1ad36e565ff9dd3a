/* MAVLink 2 link of the firmware; see ddc_link.h. */
#include "ddc_link.h"

#include <math.h>
#include <string.h>

/* ---- the generated MAVLink library, set up for one small channel ---------------------- */
#define MAVLINK_COMM_NUM_BUFFERS 1
/* the longest payload of the dialect is COMMAND_LONG's 33 bytes: a frame announcing more is
 * dropped by the parser before it is buffered */
#define MAVLINK_MAX_PAYLOAD_LEN 40
#define MAVLINK_USE_CONVENIENCE_FUNCTIONS
#define MAVLINK_NO_SIGN_PACKET
#define MAVLINK_NO_SIGNATURE_CHECK
#define MAVLINK_GET_MSG_ENTRY /* our own lookup, the table in flash (below) */
#define MAVLINK_SEND_UART_BYTES(chan, buf, len) ddc_link_send((buf), (len))

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas" /* older compilers lack some below */
#pragma GCC diagnostic ignored "-Waddress-of-packed-member"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wcast-align"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wtype-limits"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#include "../mavlink/mavlink_types.h"

mavlink_system_t mavlink_system = {DDC_LINK_SYSTEM_ID, DDC_LINK_COMPONENT_ID};

static void ddc_link_send(const uint8_t *buf, uint16_t len);
static const mavlink_msg_entry_t *mavlink_get_msg_entry(uint32_t msgid);

#include "../mavlink/diffdrive/mavlink.h"
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

/* The message table (id, CRC extra, lengths, target offsets), in flash on the AVR. */
static const mavlink_msg_entry_t ddc_msg_table[] DDC_FLASH = MAVLINK_MESSAGE_CRCS;
#define DDC_MSG_COUNT (sizeof ddc_msg_table / sizeof ddc_msg_table[0])

#if defined(__AVR__)
#define ddc_flash_copy(dst, src, n) memcpy_P((dst), (src), (n))
#else
#define ddc_flash_copy(dst, src, n) memcpy((dst), (src), (n))
#endif

static const mavlink_msg_entry_t *mavlink_get_msg_entry(uint32_t msgid)
{
    static mavlink_msg_entry_t found;
    uint8_t i;
    for (i = 0; i < DDC_MSG_COUNT; ++i) {
        ddc_flash_copy(&found, &ddc_msg_table[i], sizeof found);
        if (found.msgid == msgid) {
            return &found;
        }
    }
    return NULL;
}

/* The link being served: MAVLink's send macro has no context argument. */
static ddc_link_t *ddc_link_active;

static void ddc_link_send(const uint8_t *buf, uint16_t len)
{
    ddc_link_active->io->write(buf, len);
}

/* Whether a message of this payload length fits in the transmit queue now. */
static uint8_t fits(const ddc_link_t *link, uint8_t payload)
{
    return link->io->room() >= (uint16_t)(MAVLINK_NUM_NON_PAYLOAD_BYTES + payload);
}

static void read_def(const ddc_link_t *link, uint8_t i, ddc_param_def_t *def)
{
    ddc_flash_copy(def, &link->defs[i], sizeof *def);
}

/* ---- the parameter store -------------------------------------------------------------- */
#define STORE_HEADER 4u

uint16_t ddc_link_store_size(uint8_t n)
{
    return (uint16_t)(STORE_HEADER + 4u * n + 2u);
}

static uint8_t image_byte(const ddc_link_t *link, uint16_t i, uint16_t crc)
{
    uint16_t body = (uint16_t)(STORE_HEADER + 4u * link->n);
    if (i == 0 || i == 1) {
        return (uint8_t)'d';
    }
    if (i == 2) {
        return DDC_LINK_STORE_VERSION;
    }
    if (i == 3) {
        return link->n;
    }
    if (i < body) {
        uint8_t b[4];
        uint16_t k = (uint16_t)(i - STORE_HEADER);
        memcpy(b, &link->values[k / 4u], 4);
        return b[k % 4u];
    }
    return i == body ? (uint8_t)(crc & 0xFFu) : (uint8_t)(crc >> 8);
}

/* CRC of the body bytes (from the values, or from the EEPROM) and of the names. */
static uint16_t store_crc(const ddc_link_t *link, uint8_t from_eeprom)
{
    uint16_t crc;
    uint16_t body = (uint16_t)(STORE_HEADER + 4u * link->n);
    uint16_t i;
    uint8_t k;
    crc_init(&crc);
    for (i = 0; i < body; ++i) {
        crc_accumulate(from_eeprom ? link->io->eeprom_read(i) : image_byte(link, i, 0), &crc);
    }
    for (k = 0; k < link->n; ++k) {
        ddc_param_def_t def;
        uint8_t c;
        read_def(link, k, &def);
        for (c = 0; c < DDC_LINK_NAME_LEN && def.name[c] != '\0'; ++c) {
            crc_accumulate((uint8_t)def.name[c], &crc);
        }
        crc_accumulate(0, &crc);
    }
    return crc;
}

uint8_t ddc_link_store_byte(const ddc_link_t *link, uint16_t i)
{
    return image_byte(link, i, link->store_crc);
}

uint8_t ddc_link_store_synced(const ddc_link_t *link)
{
    return link->store_next >= ddc_link_store_size(link->n);
}

static uint8_t in_range(const ddc_param_def_t *def, float v)
{
    return isfinite(v) && v >= def->min && v <= def->max;
}

static void set_defaults(ddc_link_t *link)
{
    uint8_t k;
    for (k = 0; k < link->n; ++k) {
        ddc_param_def_t def;
        read_def(link, k, &def);
        link->values[k] = def.def;
    }
}

static uint8_t load_store(ddc_link_t *link)
{
    uint16_t body = (uint16_t)(STORE_HEADER + 4u * link->n);
    uint16_t crc;
    uint8_t k;
    if (link->io->eeprom_read(0) == 0xFFu && link->io->eeprom_read(1) == 0xFFu) {
        return DDC_LINK_STORE_BLANK;
    }
    if (link->io->eeprom_read(0) != 'd' || link->io->eeprom_read(1) != 'd'
        || link->io->eeprom_read(2) != DDC_LINK_STORE_VERSION
        || link->io->eeprom_read(3) != link->n) {
        return DDC_LINK_STORE_INVALID;
    }
    crc = store_crc(link, 1);
    if (link->io->eeprom_read(body) != (uint8_t)(crc & 0xFFu)
        || link->io->eeprom_read((uint16_t)(body + 1u)) != (uint8_t)(crc >> 8)) {
        return DDC_LINK_STORE_INVALID;
    }
    for (k = 0; k < link->n; ++k) {
        ddc_param_def_t def;
        uint8_t b[4];
        float v;
        uint8_t j;
        for (j = 0; j < 4; ++j) {
            b[j] = link->io->eeprom_read((uint16_t)(STORE_HEADER + 4u * k + j));
        }
        memcpy(&v, b, 4);
        read_def(link, k, &def);
        if (!in_range(&def, v)) {
            return DDC_LINK_STORE_INVALID;
        }
        link->values[k] = v;
    }
    return DDC_LINK_STORE_LOADED;
}

static void values_changed(ddc_link_t *link)
{
    link->store_crc = store_crc(link, 0);
    link->store_next = 0;
}

/* Write the first differing image byte, if the EEPROM is free. */
static void store_sync(ddc_link_t *link)
{
    uint16_t size = ddc_link_store_size(link->n);
    while (link->store_next < size) {
        uint16_t i = link->store_next;
        uint8_t want = ddc_link_store_byte(link, i);
        if (link->io->eeprom_read(i) != want) {
            if (link->io->eeprom_write(i, want)) {
                ++link->store_next;
            }
            return;
        }
        ++link->store_next;
    }
}

uint8_t ddc_link_init(ddc_link_t *link, const ddc_link_io_t *io, const ddc_param_def_t *defs,
                      uint8_t n, float *values)
{
    memset(link, 0, sizeof *link);
    link->io = io;
    link->defs = defs;
    link->values = values;
    link->n = n > DDC_LINK_PARAMS_MAX ? (uint8_t)DDC_LINK_PARAMS_MAX : n;
    link->list_next = link->n;
    link->param_one = 0xFFu;
    link->ack_result = 0xFFu;
    link->last_state = 0xFFu;
    link->beat = DDC_LINK_HEARTBEAT_EVERY;
    link->goal[0] = link->goal[1] = link->goal[2] = NAN;
    set_defaults(link);
    link->store = load_store(link);
    if (link->store != DDC_LINK_STORE_LOADED) {
        set_defaults(link); /* a partly read image leaves nothing behind */
    }
    values_changed(link);
    if (link->store == DDC_LINK_STORE_LOADED) {
        link->store_next = ddc_link_store_size(link->n);
    }
    mavlink_reset_channel_status(MAVLINK_COMM_0);
    return link->store;
}

uint8_t ddc_link_take_events(ddc_link_t *link)
{
    uint8_t e = link->events;
    link->events = 0;
    return e;
}

int16_t ddc_link_param_index(const ddc_link_t *link, const char *name)
{
    uint8_t k;
    for (k = 0; k < link->n; ++k) {
        ddc_param_def_t def;
        read_def(link, k, &def);
        if (strncmp(def.name, name, DDC_LINK_NAME_LEN) == 0) {
            return (int16_t)k;
        }
    }
    return -1;
}

/* ---- what comes in -------------------------------------------------------------------- */
static uint8_t for_us(uint8_t system, uint8_t component)
{
    return (system == DDC_LINK_SYSTEM_ID || system == 0)
           && (component == DDC_LINK_COMPONENT_ID || component == 0);
}

static void ack(ddc_link_t *link, uint16_t command, uint8_t result)
{
    link->ack_command = command;
    link->ack_result = result;
}

static void on_command(ddc_link_t *link, const mavlink_command_long_t *c)
{
    if (c->command == MAV_CMD_COMPONENT_ARM_DISARM) {
        if (c->param1 == 1.0f) {
            link->events |= DDC_LINK_EV_START | DDC_LINK_EV_COMMAND;
            ack(link, c->command, MAV_RESULT_ACCEPTED);
        } else if (c->param1 == 0.0f) {
            link->events |= DDC_LINK_EV_STOP | DDC_LINK_EV_COMMAND;
            ack(link, c->command, MAV_RESULT_ACCEPTED);
        } else {
            ack(link, c->command, MAV_RESULT_DENIED);
        }
    } else if (c->command == MAV_CMD_NAV_WAYPOINT) {
        /* within 100 m of the start, a heading given in degrees or NaN */
        if (isfinite(c->param5) && isfinite(c->param6) && fabsf(c->param5) <= 100.0f
            && fabsf(c->param6) <= 100.0f && (isnan(c->param4) || fabsf(c->param4) <= 360.0f)) {
            link->goal[0] = c->param5;
            link->goal[1] = -c->param6;
            link->goal[2] = isnan(c->param4) ? NAN : -c->param4 * (3.14159265f / 180.0f);
            link->events |= DDC_LINK_EV_GOAL | DDC_LINK_EV_COMMAND;
            ack(link, c->command, MAV_RESULT_ACCEPTED);
        } else {
            ack(link, c->command, MAV_RESULT_DENIED);
        }
    } else {
        ack(link, c->command, MAV_RESULT_UNSUPPORTED);
    }
}

static void on_message(ddc_link_t *link, const mavlink_message_t *msg)
{
    switch (msg->msgid) {
    case MAVLINK_MSG_ID_COMMAND_LONG: {
        mavlink_command_long_t c;
        mavlink_msg_command_long_decode(msg, &c);
        if (for_us(c.target_system, c.target_component)) {
            on_command(link, &c);
            return;
        }
        break;
    }
    case MAVLINK_MSG_ID_PARAM_SET: {
        mavlink_param_set_t p;
        int16_t k;
        mavlink_msg_param_set_decode(msg, &p);
        k = ddc_link_param_index(link, p.param_id);
        if (for_us(p.target_system, p.target_component) && k >= 0) {
            ddc_param_def_t def;
            read_def(link, (uint8_t)k, &def);
            if (in_range(&def, p.param_value)) {
                if (link->values[k] != p.param_value) {
                    link->values[k] = p.param_value;
                    values_changed(link);
                }
                link->events |= DDC_LINK_EV_PARAMS | DDC_LINK_EV_COMMAND;
            }
            link->param_one = (uint8_t)k; /* the value held: refused if unchanged */
            return;
        }
        break;
    }
    case MAVLINK_MSG_ID_PARAM_REQUEST_READ: {
        mavlink_param_request_read_t r;
        int16_t k;
        mavlink_msg_param_request_read_decode(msg, &r);
        k = r.param_index >= 0 ? r.param_index : ddc_link_param_index(link, r.param_id);
        if (for_us(r.target_system, r.target_component) && k >= 0 && k < link->n) {
            link->param_one = (uint8_t)k;
            return;
        }
        break;
    }
    case MAVLINK_MSG_ID_PARAM_REQUEST_LIST:
        if (for_us(mavlink_msg_param_request_list_get_target_system(msg),
                   mavlink_msg_param_request_list_get_target_component(msg))) {
            link->list_next = 0;
            return;
        }
        break;
    case MAVLINK_MSG_ID_HEARTBEAT:
        return; /* a ground station's: nothing to do */
    default:
        break;
    }
    ++link->rx_dropped;
}

void ddc_link_input(ddc_link_t *link, const uint8_t *bytes, uint16_t n)
{
    mavlink_message_t *rx = mavlink_get_channel_buffer(MAVLINK_COMM_0);
    mavlink_status_t *st = mavlink_get_channel_status(MAVLINK_COMM_0);
    uint16_t i;
    ddc_link_active = link;
    for (i = 0; i < n; ++i) {
        uint8_t r = mavlink_frame_char_buffer(rx, st, bytes[i], NULL, NULL);
        if (r == MAVLINK_FRAMING_OK) {
            ++link->rx_frames;
            on_message(link, rx);
        } else if (r != MAVLINK_FRAMING_INCOMPLETE) {
            /* bad CRC: drop the frame and look for the next start byte, this one included */
            ++link->rx_dropped;
            st->msg_received = MAVLINK_FRAMING_INCOMPLETE;
            st->parse_state = MAVLINK_PARSE_STATE_IDLE;
            if (bytes[i] == MAVLINK_STX) {
                st->parse_state = MAVLINK_PARSE_STATE_GOT_STX;
                rx->len = 0;
                mavlink_start_checksum(rx);
            }
        }
    }
}

/* ---- what goes out -------------------------------------------------------------------- */
static uint8_t send_param(ddc_link_t *link, uint8_t k)
{
    ddc_param_def_t def;
    if (!fits(link, MAVLINK_MSG_ID_PARAM_VALUE_LEN)) {
        return 0;
    }
    read_def(link, k, &def);
    mavlink_msg_param_value_send(MAVLINK_COMM_0, def.name, link->values[k],
                                 MAV_PARAM_TYPE_REAL32, link->n, k);
    return 1;
}

void ddc_link_telemetry(ddc_link_t *link, const ddc_link_telemetry_t *t)
{
    float c = cosf(t->theta);
    float s = sinf(t->theta);
    ddc_link_active = link;

    if (link->ack_result != 0xFFu && fits(link, MAVLINK_MSG_ID_COMMAND_ACK_LEN)) {
        mavlink_msg_command_ack_send(MAVLINK_COMM_0, link->ack_command, link->ack_result, 0, 0,
                                     0, 0);
        link->ack_result = 0xFFu;
    }
    if (link->param_one != 0xFFu && send_param(link, link->param_one)) {
        link->param_one = 0xFFu;
    }
    if (link->list_next < link->n && send_param(link, link->list_next)) {
        ++link->list_next;
    }
    if (++link->beat >= DDC_LINK_HEARTBEAT_EVERY || t->state != link->last_state) {
        if (fits(link, MAVLINK_MSG_ID_HEARTBEAT_LEN)) {
            static const uint8_t status[4] = {MAV_STATE_STANDBY, MAV_STATE_ACTIVE,
                                              MAV_STATE_STANDBY, MAV_STATE_CRITICAL};
            uint8_t base = MAV_MODE_FLAG_CUSTOM_MODE_ENABLED;
            if (t->state == DDC_LINK_DRIVING) {
                base |= MAV_MODE_FLAG_SAFETY_ARMED;
            }
            mavlink_msg_heartbeat_send(MAVLINK_COMM_0, MAV_TYPE_GROUND_ROVER,
                                       MAV_AUTOPILOT_GENERIC, base,
                                       (uint32_t)t->mode | ((uint32_t)t->state << 8),
                                       status[t->state & 3u]);
            link->beat = 0;
            link->last_state = t->state;
        }
    }
    if (fits(link, MAVLINK_MSG_ID_LOCAL_POSITION_NED_LEN)) {
        mavlink_msg_local_position_ned_send(MAVLINK_COMM_0, t->time_ms, t->x, -t->y, 0.0f,
                                            t->v * c, -t->v * s, 0.0f);
    }
    if (fits(link, MAVLINK_MSG_ID_ATTITUDE_LEN)) {
        mavlink_msg_attitude_send(MAVLINK_COMM_0, t->time_ms, 0.0f, 0.0f, -t->theta, 0.0f, 0.0f,
                                  -t->omega);
    }
    if (fits(link, MAVLINK_MSG_ID_DEBUG_VECT_LEN)) {
        char name[10] = "ticks"; /* the rest zero: MAVLink copies all 10 */
        mavlink_msg_debug_vect_send(MAVLINK_COMM_0, name, 1000u * (uint64_t)t->time_ms,
                                    (float)t->ticks[0], (float)t->ticks[1], (float)t->ir_mv);
    }
    if (fits(link, MAVLINK_MSG_ID_DEBUG_VECT_LEN)) {
        char name[10] = "pwm";
        mavlink_msg_debug_vect_send(MAVLINK_COMM_0, name, 1000u * (uint64_t)t->time_ms,
                                    (float)t->pwm[0], (float)t->pwm[1], (float)t->mode);
    }
    if (fits(link, MAVLINK_MSG_ID_NAMED_VALUE_INT_LEN)) {
        char name[10] = "faults";
        mavlink_msg_named_value_int_send(MAVLINK_COMM_0, t->time_ms, name, t->faults);
    }
    store_sync(link);
}
