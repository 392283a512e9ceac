/* ig_e2e: profile-11-style protect/check, see ig_e2e.h for the rules. */
#include "firmware/protocol/ig_e2e.h"

#include "firmware/protocol/ig_crc8.h"

ig_status ig_e2e_config_check(const ig_e2e_config *cfg)
{
    if (cfg == NULL) {
        return IG_E_ARG;
    }
    if ((cfg->mode != IG_E2E_ID_BOTH) && (cfg->mode != IG_E2E_ID_NIBBLE)) {
        return IG_E_CONFIG;
    }
    if ((cfg->max_delta_counter < 1u) || (cfg->max_delta_counter > IG_E2E_COUNTER_MAX)) {
        return IG_E_CONFIG;
    }
    return IG_OK;
}

uint8_t ig_e2e_crc(const ig_e2e_config *cfg, const uint8_t *data, size_t len)
{
    if ((cfg == NULL) || (data == NULL) || (len < IG_E2E_MIN_LEN)) {
        return 0u;
    }
    uint8_t id_bytes[2];
    id_bytes[0] = (uint8_t)(cfg->data_id & 0xFFu);
    /* NIBBLE: the high byte is not in the CRC (a zero byte stands in for
     * it); its low nibble travels explicitly in byte 1 instead. */
    id_bytes[1] = (cfg->mode == IG_E2E_ID_NIBBLE) ? 0u : (uint8_t)((cfg->data_id >> 8u) & 0xFFu);
    /* Register from 0x00, no final XOR: what AUTOSAR's chained
     * Crc_CalculateCRC8(.., 0xFF, FALSE) calls plus the final ^0xFF amount to. */
    uint8_t reg = ig_crc8_j1850_update(0u, id_bytes, 2u);
    reg = ig_crc8_j1850_update(reg, &data[1], len - 1u);
    return reg;
}

ig_status ig_e2e_protect(const ig_e2e_config *cfg, uint8_t counter, uint8_t *data, size_t len)
{
    if ((data == NULL) || (len < IG_E2E_MIN_LEN) || (counter > IG_E2E_COUNTER_MAX) ||
        (ig_e2e_config_check(cfg) != IG_OK)) {
        return IG_E_ARG;
    }
    uint8_t hi = (uint8_t)(data[1] & 0xF0u);
    if (cfg->mode == IG_E2E_ID_NIBBLE) {
        hi = (uint8_t)(((cfg->data_id >> 8u) & 0x0Fu) << 4u);
    }
    data[1] = (uint8_t)(hi | counter);
    data[0] = ig_e2e_crc(cfg, data, len);
    return IG_OK;
}

uint8_t ig_e2e_next_counter(uint8_t counter)
{
    return (counter >= IG_E2E_COUNTER_MAX) ? 0u : (uint8_t)(counter + 1u);
}

void ig_e2e_rx_init(ig_e2e_rx_state *st, const ig_e2e_config *cfg)
{
    if (st == NULL) {
        return;
    }
    st->last_counter = 0u;
    st->synced = false;
    st->allowed_delta = (ig_e2e_config_check(cfg) == IG_OK) ? cfg->max_delta_counter : 1u;
}

ig_e2e_status ig_e2e_rx_no_new_data(ig_e2e_rx_state *st)
{
    if ((st != NULL) && (st->allowed_delta < IG_E2E_COUNTER_MAX)) {
        st->allowed_delta = (uint8_t)(st->allowed_delta + 1u);
    }
    return IG_E2E_NONEWDATA;
}

uint8_t ig_e2e_counter_of(const uint8_t *data, size_t len)
{
    if ((data == NULL) || (len < IG_E2E_MIN_LEN)) {
        return 0xFFu;
    }
    return (uint8_t)(data[1] & 0x0Fu);
}

ig_e2e_status ig_e2e_check(const ig_e2e_config *cfg, ig_e2e_rx_state *st, const uint8_t *data, size_t len)
{
    if ((st == NULL) || (ig_e2e_config_check(cfg) != IG_OK)) {
        return IG_E2E_WRONGCRC;
    }
    if (data == NULL) {
        return ig_e2e_rx_no_new_data(st);
    }
    if (len < IG_E2E_MIN_LEN) {
        return IG_E2E_WRONGCRC;
    }
    const uint8_t counter = (uint8_t)(data[1] & 0x0Fu);
    if (counter > IG_E2E_COUNTER_MAX) {
        return IG_E2E_WRONGCRC; /* P11: counter 0xF is never sent */
    }
    if (cfg->mode == IG_E2E_ID_NIBBLE) {
        const uint8_t nib = (uint8_t)((data[1] >> 4u) & 0x0Fu);
        if (nib != (uint8_t)((cfg->data_id >> 8u) & 0x0Fu)) {
            return IG_E2E_WRONGCRC;
        }
    }
    if (data[0] != ig_e2e_crc(cfg, data, len)) {
        return IG_E2E_WRONGCRC;
    }
    if (!st->synced) {
        st->synced = true;
        st->last_counter = counter;
        st->allowed_delta = cfg->max_delta_counter;
        return IG_E2E_INITIAL;
    }
    const uint8_t delta =
        (uint8_t)(((uint32_t)counter + IG_E2E_COUNTER_MOD - (uint32_t)st->last_counter) % IG_E2E_COUNTER_MOD);
    if (delta == 0u) {
        return IG_E2E_REPEATED;
    }
    if (delta > st->allowed_delta) {
        st->last_counter = counter; /* resynchronise: the next consecutive frame is OK */
        st->allowed_delta = cfg->max_delta_counter;
        return IG_E2E_WRONGSEQUENCE;
    }
    st->last_counter = counter;
    st->allowed_delta = cfg->max_delta_counter;
    return (delta == 1u) ? IG_E2E_OK : IG_E2E_OKSOMELOST;
}

bool ig_e2e_is_fresh(ig_e2e_status s)
{
    return (s == IG_E2E_OK) || (s == IG_E2E_OKSOMELOST);
}
