/* ig_urdf_xml: the small, strict XML reader under the URDF importer (host).
 *
 * Reads a document into a flat element tree (elements in document order,
 * each with its line, parent, children and attributes); text content is
 * skipped. Accepted: an optional UTF-8 byte-order mark, the XML declaration
 * and other processing instructions, comments, CDATA sections (skipped as
 * text), elements and attributes (single or double quotes) with the five
 * predefined entities and character references below 128 in values.
 * Refused: a DOCTYPE (no entity definitions, so no expansion attacks), other
 * entities, duplicate attributes, mismatched or unclosed tags, '<' in a
 * value, text or a second element after the root element, NUL bytes.
 * Bounded: at most IG_URDF_MAX_BYTES of input, IG_URDF_MAX_ELEMENTS
 * elements, IG_URDF_MAX_DEPTH nesting and IG_URDF_MAX_ATTRS attributes per
 * element; iterative (no recursion), every loop bounded by the input length.
 * Memory: a few heap blocks proportional to the input, released by
 * ig_urdf_xml_free. */
#ifndef IG_URDF_XML_H
#define IG_URDF_XML_H

#include "models/core/ig_status.h"

#include <stddef.h>
#include <stdint.h>

#define IG_URDF_XML_NONE UINT32_MAX

typedef struct {
    const char *name;     /* NUL-terminated (in the document's arena) */
    uint32_t line;        /* 1-based line of the '<' */
    uint32_t parent;      /* element index, IG_URDF_XML_NONE for the root */
    uint32_t first_child; /* IG_URDF_XML_NONE if none */
    uint32_t next_sibling;
    uint32_t first_attr;  /* index into attrs */
    uint32_t n_attrs;
} ig_urdf_xml_element;

typedef struct {
    const char *name;  /* NUL-terminated */
    const char *value; /* decoded, NUL-terminated */
    uint32_t line;
} ig_urdf_xml_attr;

typedef struct {
    ig_urdf_xml_element *elements; /* elements[0] is the root */
    uint32_t n_elements;
    ig_urdf_xml_attr *attrs;
    uint32_t n_attrs;
    char *arena; /* names and decoded values */
} ig_urdf_xml_doc;

/* Parses text[0..len-1]. On IG_OK *doc holds the tree (free it with
 * ig_urdf_xml_free). On error (IG_E_FORMAT malformed, IG_E_RANGE a bound
 * exceeded, IG_E_IO out of memory, IG_E_ARG NULL) *doc is empty, *err_line
 * is the line of the fault, err_element the innermost open element's tag (or
 * "") and msg one line saying what is wrong. */
ig_status ig_urdf_xml_parse(const char *text, size_t len, ig_urdf_xml_doc *doc, uint32_t *err_line,
                            char *err_element, size_t element_cap, char *msg, size_t msg_cap);

/* Releases what ig_urdf_xml_parse allocated; safe on an empty or freed doc. */
void ig_urdf_xml_free(ig_urdf_xml_doc *doc);

/* The value of attribute `name` of element e, or NULL when absent. */
const char *ig_urdf_xml_attr_value(const ig_urdf_xml_doc *doc, uint32_t e, const char *name);

#endif
