/*
 * status.c - names of the status codes, and the error kept on a scene's
 * handle.  Below every file that reports an error; it leans only on
 * alloc.c.
 */
#include <string.h>

#include "internal.h"

VC_API const char *vc_status_str(vc_status status)
{
	switch (status) {
	case VC_OK: return "success";
	case VC_ERR_SYNTAX: return "syntax error";
	case VC_ERR_NOMEM: return "out of memory";
	case VC_ERR_IO: return "input/output error";
	case VC_ERR_RANGE: return "value out of range";
	case VC_ERR_MISUSE: return "API misuse";
	case VC_ERR_LIMIT: return "limit exceeded";
	case VC_ERR_CANCELLED: return "cancelled";
	}
	return "unknown status";
}

void vc__error_free(vc_scene *s)
{
	if (s->err_msg)
		vc__free(s, s->err_msg, strlen(s->err_msg) + 1);
	if (s->err_file)
		vc__free(s, s->err_file, strlen(s->err_file) + 1);
	s->err_msg = s->err_file = NULL;
}

static char *dup_string(vc_scene *s, const char *text)
{
	size_t n = strlen(text) + 1;
	char *p = vc__alloc(s, n);
	if (p)
		memcpy(p, text, n);
	return p;
}

VC_API vc_status vc_scene_fail(vc_scene *s, vc_status status, const char *file,
                               int line, int col, const char *message)
{
	/* a code outside the enumeration would read as some other error, or
	 * as none: it is a misuse of this call */
	if ((unsigned)status > (unsigned)VC_ERR_CANCELLED)
		status = VC_ERR_MISUSE;
	if (!s)
		return status;
	vc__error_free(s);
	if (status == VC_OK) {
		/* no error, as a new scene has */
		s->err.status = VC_OK;
		s->err.line = s->err.col = 0;
		s->err.message = s->err.file = "";
		return VC_OK;
	}
	s->err.status = status;
	/* 0 is "no place"; lines and columns count from 1 */
	s->err.line = line > 0 ? line : 0;
	s->err.col = col > 0 ? col : 0;
	s->err_msg = dup_string(s, message ? message : vc_status_str(status));
	s->err_file = dup_string(s, file ? file : "");
	/* Out of memory while recording an error: keep a static text. */
	s->err.message = s->err_msg ? s->err_msg : vc_status_str(status);
	s->err.file = s->err_file ? s->err_file : "";
	return status;
}
