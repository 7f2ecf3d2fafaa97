/* status.c - names of the status codes. */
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
