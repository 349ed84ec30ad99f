#pragma once

#include <stdexcept>
#include <string>

namespace alesph
{
  /**
   * Error in the user's input: names the parameter, the value given and what
   * is allowed. The application turns it into a message and a non-zero exit
   * code before anything that looks like a result is written.
   */
  class InputError : public std::runtime_error
  {
  public:
    InputError(const std::string &parameter,
               const std::string &value,
               const std::string &allowed)
        : std::runtime_error("Invalid input: parameter '" + parameter +
                             "' has value '" + value + "'; allowed: " + allowed)
        , parameter(parameter)
        , value(value)
    {
    }

    std::string parameter;
    std::string value;
  };

  /**
   * A run that became unstable (NaN, J <= 0, energy growth). The message says
   * when, where and which quantity; the solver writes a last output before
   * throwing it.
   */
  class InstabilityError : public std::runtime_error
  {
  public:
    explicit InstabilityError(const std::string &what)
        : std::runtime_error(what)
    {
    }
  };

  /**
   * A run stopped by SIGTERM or SIGINT after writing a checkpoint: the
   * message says where it is and how to continue.
   */
  class InterruptedError : public std::runtime_error
  {
  public:
    explicit InterruptedError(const std::string &what)
        : std::runtime_error(what)
    {
    }
  };
} // namespace alesph
