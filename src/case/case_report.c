/* Errors that say where, for the case-file reader and the cross-key
 * checks (case/case_report.h). */
#include "case/case_report.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "case/suggest.h"

/* File entries read "FILE:LINE: section.key: why"; overrides read
 * "--set section.key=value: why" with err->file "--set". */
ft_status ft_case_report(ft_error *err, const ft_case_where *o, ft_status code, const char *key,
                         const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft_status st = ft_case_vreport(err, o, code, key, fmt, ap);
    va_end(ap);
    return st;
}

ft_status ft_case_vreport(ft_error *err, const ft_case_where *o, ft_status code, const char *key,
                          const char *fmt, va_list ap)
{
    if (!err)
        return code;
    if (!o->assignment)
        return ft_error_vset_at(err, code, o->file, o->line, key, fmt, ap);
    char body[FT_ERROR_MSG_LEN];
    vsnprintf(body, sizeof body, fmt, ap);
    ft_error_set(err, code, "--set %.200s: %.800s", o->assignment, body);
    snprintf(err->file, sizeof err->file, "--set");
    snprintf(err->key, sizeof err->key, "%s", key ? key : "");
    return code;
}

/* ---- where each key came from (ft_case_origin) ----------------------------- */

int ft_case_origin_slot(int wings)
{
    return wings == FT_WINGS_RIGHT ? 1 : wings == FT_WINGS_LEFT ? 2 : 0;
}

void ft_case_note_origin(ft_case *c, const ft_case_key *k, int wings, int line)
{
    ptrdiff_t i = k - ft_case_keys_at(0);
    if (i >= 0 && i < FT_CASE_KEYS_CAP)
        c->origin.line[i][ft_case_origin_slot(wings)] = line;
}

int ft_case_key_origin(const ft_case *c, const char *section_key)
{
    char section[FT_CASE_SECTION_CAP], key[FT_CASE_KEY_CAP + 1];
    if (!ft_case_split_name(section_key, strlen(section_key), section, sizeof section, key,
                            sizeof key))
        return 0;
    const ft_case_key *k = ft_case_key_find(section, key);
    if (!k)
        return 0;
    ptrdiff_t i = k - ft_case_keys_at(0);
    if (i < 0 || i >= FT_CASE_KEYS_CAP)
        return 0;
    int slot = ft_case_origin_slot(ft_case_section_wings(section));
    int line = c->origin.line[i][slot];
    return line != 0 || slot == 0 ? line : c->origin.line[i][0];
}

/* "section.key" for err->key. */
void ft_case_full_key(char *buf, size_t cap, const char *section, const char *key)
{
    snprintf(buf, cap, "%.60s.%.60s", section, key);
}

static const char *sections_text(char *buf, size_t cap)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < ft_case_section_count(); i++) {
        int n = snprintf(buf + used, cap - used, "%s%s", i ? ", " : "", ft_case_section_at(i));
        if (n < 0 || (size_t)n >= cap - used)
            break;
        used += (size_t)n;
    }
    return buf;
}

ft_status ft_case_unknown_section(ft_error *err, const ft_case_where *o, const char *section)
{
    ft_suggest sg;
    ft_suggest_init(&sg, section);
    for (int i = 0; i < ft_case_section_count(); i++)
        ft_suggest_consider(&sg, ft_case_section_at(i));
    char shown[FT_CASE_SECTION_CAP + 2], list[256];
    snprintf(shown, sizeof shown, "[%.60s]", section);
    const char *best = ft_suggest_best(&sg);
    if (best)
        return ft_case_report(err, o, FT_EKEY, shown, "unknown section; did you mean [%s]?", best);
    return ft_case_report(err, o, FT_EKEY, shown, "unknown section (sections: %s)",
                          sections_text(list, sizeof list));
}

static int key_valid_in(const ft_case_key *k, const char *section)
{
    return strcmp(k->info.section, section) == 0 ||
           (k->scope == FT_SCOPE_WING && ft_case_section_wings(section));
}

/* Unknown key: say where it belongs if it exists elsewhere, else suggest
 * the closest key of this section, else of any section. */
ft_status ft_case_unknown_key(ft_error *err, const ft_case_where *o, const char *section,
                              const char *key)
{
    char fk[FT_ERROR_KEY_LEN];
    ft_case_full_key(fk, sizeof fk, section, key);
    char where[160] = "";
    for (int i = 0; i < ft_case_keys_size(); i++) {
        const ft_case_key *k = ft_case_keys_at(i);
        if (strcmp(k->info.key, key) != 0)
            continue;
        if (ft_case_section_wings(section) && strcmp(k->info.section, "kinematics") == 0)
            return ft_case_report(err, o, FT_EKEY, fk,
                                  "key '%s' is shared by both wings; it belongs in [kinematics]", key);
        if (k->scope == FT_SCOPE_WING)
            return ft_case_report(err, o, FT_EKEY, fk,
                                  "unknown key in [%s]: key '%s' belongs in [kinematics] (or "
                                  "[kinematics.right] / [kinematics.left] for one wing)",
                                  section, key);
        size_t used = strlen(where);
        snprintf(where + used, sizeof where - used, "%s[%s]", used ? " or " : "",
                 k->info.section);
    }
    if (where[0])
        return ft_case_report(err, o, FT_EKEY, fk, "unknown key in [%s]: key '%s' belongs in %s",
                              section, key, where);
    ft_suggest here, anywhere;
    ft_suggest_init(&here, key);
    ft_suggest_init(&anywhere, key);
    const ft_case_key *best_any = NULL;
    for (int i = 0; i < ft_case_keys_size(); i++) {
        const ft_case_key *k = ft_case_keys_at(i);
        if (key_valid_in(k, section)) {
            ft_suggest_consider(&here, k->info.key);
        } else {
            const char *before = ft_suggest_best(&anywhere);
            ft_suggest_consider(&anywhere, k->info.key);
            if (ft_suggest_best(&anywhere) != before)
                best_any = k;
        }
    }
    const char *best = ft_suggest_best(&here);
    const char *why_case = here.best_distance == 0 ? " (keys are case-sensitive)" : "";
    if (best)
        return ft_case_report(err, o, FT_EKEY, fk, "unknown key '%s' in [%s]; did you mean '%s'?%s",
                              key, section, best, why_case);
    if (best_any)
        return ft_case_report(err, o, FT_EKEY, fk,
                              "unknown key '%s' in [%s]; did you mean '%s' in [%s]?", key, section,
                              best_any->info.key, best_any->info.section);
    return ft_case_report(err, o, FT_EKEY, fk,
                          "unknown key '%s' in [%s] ('flaptrim keys' lists every key)", key, section);
}

/* Split "a.b.c" at its last dot into section "a.b" and key "c". */
int ft_case_split_name(const char *name, size_t n, char *section, size_t scap, char *key,
                       size_t kcap)
{
    while (n > 0 && isspace((unsigned char)name[n - 1]))
        n--;
    while (n > 0 && isspace((unsigned char)*name)) {
        name++;
        n--;
    }
    const char *dot = NULL;
    for (size_t i = 0; i < n; i++)
        if (name[i] == '.')
            dot = name + i;
    if (!dot || dot == name || dot == name + n - 1)
        return 0;
    size_t ns = (size_t)(dot - name), nk = n - ns - 1;
    if (ns >= scap || nk >= kcap)
        return 0;
    memcpy(section, name, ns);
    section[ns] = '\0';
    memcpy(key, dot + 1, nk);
    key[nk] = '\0';
    return 1;
}
