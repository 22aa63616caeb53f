// SPDX-License-Identifier: GPL-3.0-or-later
// The exceptions hpdsmt throws for the caller's mistakes. Library code never aborts;
// only apps/ turns these into exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace hpdsmt {

/// Base of every hpdsmt exception.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be read or written, or its contents are malformed.
/// The message names the file, the place (line or byte offset) and the problem.
class IoError : public Error {
 public:
  using Error::Error;
};

/// The input's topology does not meet an algorithm's contract (open, non-manifold, ...).
class TopologyError : public Error {
 public:
  using Error::Error;
};

/// An option or argument is out of its valid range.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

}  // namespace hpdsmt
