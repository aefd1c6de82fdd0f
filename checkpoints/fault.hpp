#pragma once
// Fault injection for the reliability tests (tests/kill_harness.cpp): with the environment
// variable GS_FAULT=NAME:N set, the N-th time the program passes fault point NAME it kills
// itself with SIGKILL, as a power cut or `kill -9` would at exactly that instant. Unset (the
// normal case) a fault point costs one comparison. Points:
//   checkpoint.tmp_written   the temporary checkpoint file is complete, not yet renamed
//   checkpoint.renamed       the checkpoint is in place, its journal event not yet written
//   journal.half_line        half of a journal line has been written and synced
namespace gs::ckpt {

// True when this call is the configured N-th pass of NAME (the caller then does what a
// crash would leave, e.g. a half-written line, and calls die()).
bool fault_point(const char* name);
[[noreturn]] void die();

}  // namespace gs::ckpt
