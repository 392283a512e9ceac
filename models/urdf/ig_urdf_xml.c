/* ig_urdf_xml: strict, bounded XML reader (see the header). A single forward
 * pass over the text: every step advances the cursor, so the run time is
 * linear in the input. */
#include "models/urdf/ig_urdf_xml.h"

#include "models/urdf/ig_urdf.h"

#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* XML names longer than this are refused (URDF's are short). */
#define XML_NAME_MAX 127u

typedef struct {
    const char *t;
    size_t n;
    size_t i;
    uint32_t line;
    ig_urdf_xml_doc *doc;
    size_t el_cap;
    size_t at_cap;
    size_t arena_cap;
    size_t arena_used;
    uint32_t stack[IG_URDF_MAX_DEPTH];
    uint32_t last_child[IG_URDF_MAX_DEPTH + 1u];
    uint32_t depth;
    bool root_seen;
    bool root_closed;
    const char *tag; /* the tag being read (for error messages), NULL between tags */
    ig_status st;
    uint32_t err_line;
    char msg[256];
} xml_parser;

static void fail(xml_parser *p, ig_status st, const char *fmt, ...)
{
    if (p->st != IG_OK) {
        return; /* keep the first fault */
    }
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(p->msg, sizeof p->msg, fmt, ap);
    va_end(ap);
    p->st = st;
    p->err_line = p->line;
}

/* The same, for a fault that belongs to a construct opened at `line`
 * (an unterminated comment is reported where it starts, not at the end). */
static void fail_at(xml_parser *p, uint32_t line, const char *what)
{
    if (p->st == IG_OK) {
        fail(p, IG_E_FORMAT, "%s", what);
        p->err_line = line;
    }
}

static bool at_end(const xml_parser *p)
{
    return p->i >= p->n;
}

static char cur(const xml_parser *p)
{
    return at_end(p) ? '\0' : p->t[p->i];
}

static void advance(xml_parser *p)
{
    if (!at_end(p)) {
        if (p->t[p->i] == '\n') {
            p->line++;
        }
        p->i++;
    }
}

static bool starts_with(const xml_parser *p, const char *s)
{
    size_t k = strlen(s);
    return ((p->n - p->i) >= k) && (memcmp(p->t + p->i, s, k) == 0);
}

static bool is_space(char c)
{
    return (c == ' ') || (c == '\t') || (c == '\r') || (c == '\n');
}

static bool is_name_start(char c)
{
    return ((c >= 'A') && (c <= 'Z')) || ((c >= 'a') && (c <= 'z')) || (c == '_') || (c == ':');
}

static bool is_name_char(char c)
{
    return is_name_start(c) || ((c >= '0') && (c <= '9')) || (c == '.') || (c == '-');
}

static void skip_space(xml_parser *p)
{
    while (!at_end(p) && is_space(cur(p))) {
        advance(p);
    }
}

/* Skips past the terminator `end` (e.g. "-->"); false when it never comes. */
static bool skip_past(xml_parser *p, const char *end)
{
    while (!at_end(p)) {
        if (starts_with(p, end)) {
            for (size_t k = strlen(end); k > 0u; k--) {
                advance(p);
            }
            return true;
        }
        if (cur(p) == '\0') {
            return false;
        }
        advance(p);
    }
    return false;
}

/* Appends n bytes plus a NUL to the arena; returns the copy or NULL. */
static char *arena_put(xml_parser *p, const char *s, size_t n)
{
    if ((p->arena_cap - p->arena_used) < (n + 1u)) {
        fail(p, IG_E_RANGE, "internal arena full");
        return NULL;
    }
    char *dst = p->doc->arena + p->arena_used;
    memcpy(dst, s, n);
    dst[n] = '\0';
    p->arena_used += n + 1u;
    return dst;
}

/* Reads an XML name into the arena. */
static const char *read_name(xml_parser *p, const char *what)
{
    if (!is_name_start(cur(p))) {
        if (at_end(p)) {
            fail(p, IG_E_FORMAT, "end of file where a %s was expected", what);
        } else {
            fail(p, IG_E_FORMAT, "expected a %s, found '%c'", what, cur(p));
        }
        return NULL;
    }
    size_t start = p->i;
    while (!at_end(p) && is_name_char(cur(p))) {
        advance(p);
    }
    size_t len = p->i - start;
    if (len > XML_NAME_MAX) {
        fail(p, IG_E_FORMAT, "%s longer than %u characters", what, XML_NAME_MAX);
        return NULL;
    }
    return arena_put(p, p->t + start, len);
}

static int hex_digit(char c)
{
    if ((c >= '0') && (c <= '9')) {
        return c - '0';
    }
    if ((c >= 'a') && (c <= 'f')) {
        return (c - 'a') + 10;
    }
    if ((c >= 'A') && (c <= 'F')) {
        return (c - 'A') + 10;
    }
    return -1;
}

/* Decodes one entity at the cursor ('&'); returns the character or -1. */
static int read_entity(xml_parser *p)
{
    static const struct {
        const char *ref;
        char c;
    } k_named[] = {{"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}};
    for (size_t k = 0u; k < (sizeof k_named / sizeof k_named[0]); k++) {
        if (starts_with(p, k_named[k].ref)) {
            for (size_t m = strlen(k_named[k].ref); m > 0u; m--) {
                advance(p);
            }
            return (int)k_named[k].c;
        }
    }
    if (starts_with(p, "&#")) {
        advance(p);
        advance(p);
        int base = 10;
        if (cur(p) == 'x') {
            base = 16;
            advance(p);
        }
        int value = 0;
        int digits = 0;
        while (!at_end(p) && (cur(p) != ';') && (digits < 8)) {
            int d = hex_digit(cur(p));
            if ((d < 0) || (d >= base)) {
                break;
            }
            value = (value * base) + d;
            digits++;
            advance(p);
        }
        if ((digits > 0) && (cur(p) == ';') && (value > 0) && (value < 128)) {
            advance(p);
            return value;
        }
        fail(p, IG_E_FORMAT, "character reference not accepted (only &#1; to &#127;)");
        return -1;
    }
    fail(p, IG_E_FORMAT, "entity not accepted (only &lt; &gt; &amp; &quot; &apos; and ASCII &#N;)");
    return -1;
}

/* Reads a quoted attribute value, decoded, into the arena. */
static const char *read_value(xml_parser *p)
{
    char q = cur(p);
    if ((q != '"') && (q != '\'')) {
        fail(p, IG_E_FORMAT, "attribute value must be quoted");
        return NULL;
    }
    const uint32_t start_line = p->line;
    advance(p);
    /* Decoding never lengthens the text, so the arena slot is sized by the
     * raw length; reserve it first. */
    size_t start_used = p->arena_used;
    char *dst = p->doc->arena + p->arena_used;
    size_t room = p->arena_cap - p->arena_used;
    size_t n = 0u;
    while (true) {
        if (at_end(p)) {
            fail_at(p, start_line, "unterminated attribute value");
            return NULL;
        }
        char c = cur(p);
        if (c == q) {
            advance(p);
            break;
        }
        if ((c == '<') || (c == '\0')) {
            fail(p, IG_E_FORMAT, (c == '<') ? "'<' inside an attribute value" : "NUL byte in the file");
            return NULL;
        }
        int out = (int)(unsigned char)c;
        if (c == '&') {
            out = read_entity(p);
            if (out < 0) {
                return NULL;
            }
        } else {
            advance(p);
        }
        if ((n + 1u) >= room) {
            fail(p, IG_E_RANGE, "internal arena full");
            return NULL;
        }
        dst[n] = (char)out;
        n++;
    }
    dst[n] = '\0';
    p->arena_used = start_used + n + 1u;
    return dst;
}

static void open_element(xml_parser *p, const char *name, uint32_t line, bool *is_empty)
{
    p->tag = name;
    if (p->root_closed) {
        fail(p, IG_E_FORMAT, "a second root element <%s> after the document's root", name);
        return;
    }
    if (p->doc->n_elements >= p->el_cap) {
        fail(p, IG_E_RANGE, "more than %u elements", IG_URDF_MAX_ELEMENTS);
        return;
    }
    uint32_t idx = p->doc->n_elements;
    ig_urdf_xml_element *e = &p->doc->elements[idx];
    e->name = name;
    e->line = line;
    e->parent = (p->depth > 0u) ? p->stack[p->depth - 1u] : IG_URDF_XML_NONE;
    e->first_child = IG_URDF_XML_NONE;
    e->next_sibling = IG_URDF_XML_NONE;
    e->first_attr = p->doc->n_attrs;
    e->n_attrs = 0u;
    p->doc->n_elements++;
    if (p->depth > 0u) {
        uint32_t prev = p->last_child[p->depth];
        if (prev == IG_URDF_XML_NONE) {
            p->doc->elements[e->parent].first_child = idx;
        } else {
            p->doc->elements[prev].next_sibling = idx;
        }
        p->last_child[p->depth] = idx;
    }
    p->root_seen = true;

    /* attributes */
    while (p->st == IG_OK) {
        bool had_space = is_space(cur(p));
        skip_space(p);
        if (at_end(p)) {
            char what[200];
            (void)snprintf(what, sizeof what, "end of file inside the tag <%s>", name);
            fail_at(p, line, what);
            return;
        }
        if (cur(p) == '/') {
            advance(p);
            if (cur(p) != '>') {
                fail(p, IG_E_FORMAT, "expected '>' after '/' in <%s>", name);
                return;
            }
            advance(p);
            *is_empty = true;
            break;
        }
        if (cur(p) == '>') {
            advance(p);
            *is_empty = false;
            break;
        }
        if (!had_space) {
            fail(p, IG_E_FORMAT, "expected whitespace before an attribute in <%s>", name);
            return;
        }
        uint32_t aline = p->line;
        const char *an = read_name(p, "attribute name");
        if (an == NULL) {
            return;
        }
        skip_space(p);
        if (cur(p) != '=') {
            fail(p, IG_E_FORMAT, "expected '=' after attribute %s", an);
            return;
        }
        advance(p);
        skip_space(p);
        const char *av = read_value(p);
        if (av == NULL) {
            return;
        }
        for (uint32_t k = 0u; k < e->n_attrs; k++) {
            if (strcmp(p->doc->attrs[e->first_attr + k].name, an) == 0) {
                fail(p, IG_E_FORMAT, "duplicate attribute %s", an);
                return;
            }
        }
        if ((e->n_attrs >= IG_URDF_MAX_ATTRS) || (p->doc->n_attrs >= p->at_cap)) {
            fail(p, IG_E_RANGE, "more than %u attributes in <%s>", IG_URDF_MAX_ATTRS, name);
            return;
        }
        ig_urdf_xml_attr *a = &p->doc->attrs[p->doc->n_attrs];
        a->name = an;
        a->value = av;
        a->line = aline;
        p->doc->n_attrs++;
        e->n_attrs++;
    }
    if (p->st != IG_OK) {
        return;
    }
    p->tag = NULL;
    if (*is_empty) {
        if (p->depth == 0u) {
            p->root_closed = true;
        }
        return;
    }
    if (p->depth >= IG_URDF_MAX_DEPTH) {
        fail(p, IG_E_RANGE, "elements nested deeper than %u", IG_URDF_MAX_DEPTH);
        return;
    }
    p->stack[p->depth] = idx;
    p->depth++;
    p->last_child[p->depth] = IG_URDF_XML_NONE;
}

static void close_element(xml_parser *p)
{
    const char *name = read_name(p, "element name");
    if (name == NULL) {
        return;
    }
    p->tag = name;
    skip_space(p);
    if (cur(p) != '>') {
        fail(p, IG_E_FORMAT, "expected '>' after </%s", name);
        return;
    }
    advance(p);
    if (p->depth == 0u) {
        fail(p, IG_E_FORMAT, "closing tag </%s> without an open element", name);
        return;
    }
    const char *open = p->doc->elements[p->stack[p->depth - 1u]].name;
    if (strcmp(open, name) != 0) {
        fail(p, IG_E_FORMAT, "closing tag </%s> does not match <%s> (line %u)", name, open,
             (unsigned)p->doc->elements[p->stack[p->depth - 1u]].line);
        return;
    }
    p->tag = NULL;
    p->depth--;
    if (p->depth == 0u) {
        p->root_closed = true;
    }
}

static void parse_markup(xml_parser *p)
{
    uint32_t line = p->line;
    if (starts_with(p, "<?")) {
        if (!skip_past(p, "?>")) {
            fail_at(p, line, "unterminated processing instruction");
        }
    } else if (starts_with(p, "<!--")) {
        if (!skip_past(p, "-->")) {
            fail_at(p, line, "unterminated comment");
        }
    } else if (starts_with(p, "<![CDATA[")) {
        if (p->depth == 0u) {
            fail(p, IG_E_FORMAT, "CDATA outside the root element");
        } else if (!skip_past(p, "]]>")) {
            fail_at(p, line, "unterminated CDATA section");
        }
    } else if (starts_with(p, "<!")) {
        fail(p, IG_E_FORMAT, "DOCTYPE and markup declarations are not accepted");
    } else if (starts_with(p, "</")) {
        advance(p);
        advance(p);
        close_element(p);
    } else {
        advance(p);
        const char *name = read_name(p, "element name");
        if (name != NULL) {
            bool empty = false;
            open_element(p, name, line, &empty);
        }
    }
}

void ig_urdf_xml_free(ig_urdf_xml_doc *doc)
{
    if (doc == NULL) {
        return;
    }
    free(doc->elements);
    free(doc->attrs);
    free(doc->arena);
    doc->elements = NULL;
    doc->attrs = NULL;
    doc->arena = NULL;
    doc->n_elements = 0u;
    doc->n_attrs = 0u;
}

static void copy_str(char *dst, size_t cap, const char *src)
{
    if ((dst != NULL) && (cap > 0u)) {
        (void)snprintf(dst, cap, "%s", src);
    }
}

ig_status ig_urdf_xml_parse(const char *text, size_t len, ig_urdf_xml_doc *doc, uint32_t *err_line,
                            char *err_element, size_t element_cap, char *msg, size_t msg_cap)
{
    if ((doc == NULL) || (err_line == NULL) || ((text == NULL) && (len > 0u))) {
        return IG_E_ARG;
    }
    doc->elements = NULL;
    doc->attrs = NULL;
    doc->arena = NULL;
    doc->n_elements = 0u;
    doc->n_attrs = 0u;
    *err_line = 0u;
    copy_str(err_element, element_cap, "");
    copy_str(msg, msg_cap, "");
    if (len > (size_t)IG_URDF_MAX_BYTES) {
        copy_str(msg, msg_cap, "file larger than the accepted maximum");
        return IG_E_RANGE;
    }
    /* "<a/>" is the shortest element, ' a=""' the shortest attribute. */
    size_t el_cap = (len / 4u) + 1u;
    if (el_cap > (size_t)IG_URDF_MAX_ELEMENTS) {
        el_cap = IG_URDF_MAX_ELEMENTS;
    }
    size_t at_cap = (len / 5u) + 1u;
    if (at_cap > ((size_t)IG_URDF_MAX_ELEMENTS * IG_URDF_MAX_ATTRS)) {
        at_cap = (size_t)IG_URDF_MAX_ELEMENTS * IG_URDF_MAX_ATTRS;
    }
    xml_parser p;
    memset(&p, 0, sizeof p);
    p.t = text;
    p.n = len;
    p.line = 1u;
    p.doc = doc;
    p.el_cap = el_cap;
    p.at_cap = at_cap;
    /* every stored name or value is shorter than its source text by at
     * least one character (its delimiter), which pays for its NUL */
    p.arena_cap = len + 16u;
    p.st = IG_OK;
    doc->elements = malloc(el_cap * sizeof doc->elements[0]);
    doc->attrs = malloc(at_cap * sizeof doc->attrs[0]);
    doc->arena = malloc(p.arena_cap);
    if ((doc->elements == NULL) || (doc->attrs == NULL) || (doc->arena == NULL)) {
        ig_urdf_xml_free(doc);
        copy_str(msg, msg_cap, "out of memory");
        return IG_E_IO;
    }
    if (starts_with(&p, "\xEF\xBB\xBF")) {
        p.i = 3u;
    }
    while ((p.st == IG_OK) && !at_end(&p)) {
        char c = cur(&p);
        if (c == '<') {
            parse_markup(&p);
        } else if (c == '\0') {
            fail(&p, IG_E_FORMAT, "NUL byte in the file");
        } else if ((p.depth == 0u) && !is_space(c)) {
            fail(&p, IG_E_FORMAT, "text outside the root element");
        } else {
            advance(&p); /* text content: not used by URDF */
        }
    }
    if ((p.st == IG_OK) && (p.depth > 0u)) {
        /* reported at the element left open */
        const ig_urdf_xml_element *open = &doc->elements[p.stack[p.depth - 1u]];
        fail(&p, IG_E_FORMAT, "end of file with <%s> still open", open->name);
        p.err_line = open->line;
    }
    if ((p.st == IG_OK) && !p.root_seen) {
        fail(&p, IG_E_FORMAT, "no root element");
        p.err_line = 0u; /* the whole file: no line applies */
    }
    if (p.st != IG_OK) {
        *err_line = p.err_line;
        if (p.tag != NULL) {
            copy_str(err_element, element_cap, p.tag);
        } else if (p.depth > 0u) {
            copy_str(err_element, element_cap, doc->elements[p.stack[p.depth - 1u]].name);
        } else {
            copy_str(err_element, element_cap, "");
        }
        copy_str(msg, msg_cap, p.msg);
        ig_urdf_xml_free(doc);
        return p.st;
    }
    return IG_OK;
}

const char *ig_urdf_xml_attr_value(const ig_urdf_xml_doc *doc, uint32_t e, const char *name)
{
    if ((doc == NULL) || (e >= doc->n_elements) || (name == NULL)) {
        return NULL;
    }
    const ig_urdf_xml_element *el = &doc->elements[e];
    for (uint32_t k = 0u; k < el->n_attrs; k++) {
        if (strcmp(doc->attrs[el->first_attr + k].name, name) == 0) {
            return doc->attrs[el->first_attr + k].value;
        }
    }
    return NULL;
}
