/* study/internal.h — private: what the study layer's files share (the
 * message and MPI hooks of flaptrim/study.h, read with their defaults). */
#ifndef FT_STUDY_INTERNAL_H
#define FT_STUDY_INTERNAL_H

#include "flaptrim/study.h"

/* A printf-formatted line to hooks->message (nothing when it is NULL). */
void ft_study_say(const ft_study_hooks *h, ft_study_message kind, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* dir + "/" + name into buf (FT_PATH_MAX); 0, or -1 when it does not fit. */
int ft_study_path(char *buf, const char *dir, const char *name);

/* This process's rank (0 without hooks). */
int ft_study_rank(const ft_study_hooks *h);

/* hooks->agree(st), or st when there is none. */
ft_status ft_study_agree(const ft_study_hooks *h, ft_status st, ft_error *err);

#endif
