#pragma once

#include <cctype>
#include <sstream>
#include <stdexcept>
#include <string>

namespace alesph
{
  /** @p x as a stream writes it (6 significant digits): the value an
   * InputError names. */
  inline std::string
  number_text(const double x)
  {
    std::ostringstream o;
    o << x;
    return o.str();
  }

  /**
   * The human part of a deal.II exception's text (ExceptionBase::what()),
   * on one line: its "Additional information" (else its violated
   * condition), without the stack trace, white space collapsed.
   */
  inline std::string
  one_line_message(const std::string &what)
  {
    std::string text = what;
    for (const char *key :
         {"Additional information:", "The violated condition was:"})
      if (const auto pos = what.find(key); pos != std::string::npos)
        {
          text = what.substr(pos + std::string(key).size());
          break;
        }
    if (const auto end = text.find("Stacktrace:"); end != std::string::npos)
      text = text.substr(0, end);
    std::string out;
    bool        space = false;
    for (const char c : text)
      if (std::isspace(static_cast<unsigned char>(c)))
        space = !out.empty();
      else
        {
          if (space)
            out += ' ';
          out += c;
          space = false;
        }
    return out;
  }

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
   * A run that became unstable (NaN, J <= 0, energy growth, clumping, a
   * collapsed time step). The message says when, where and which quantity,
   * and names the cause ("(cause: ...)"); the solver writes a last output
   * before throwing it.
   */
  class InstabilityError : public std::runtime_error
  {
  public:
    /** What the instability guard (instability_guard.cc) detected. */
    enum class Cause
    {
      unspecified,
      not_a_number,      ///< NaN or inf in v, P, x or J
      inverted,          ///< J = det F <= 0
      inverted_material, ///< J_Psi <= 0 (ALE)
      energy_growth,     ///< E - W_ext > E(0) beyond the tolerance
      clumping,          ///< two neighbours closer than the fraction
      time_step_collapse ///< the step (70) collapsed
    };

    explicit InstabilityError(const std::string &what,
                              const Cause        cause = Cause::unspecified)
        : std::runtime_error(what)
        , cause(cause)
    {
    }

    /** The short name of @p c, as the messages print it after "cause: ". */
    static const char *
    cause_name(const Cause c)
    {
      switch (c)
        {
          case Cause::not_a_number:
            return "NaN";
          case Cause::inverted:
            return "J <= 0";
          case Cause::inverted_material:
            return "J_Psi <= 0";
          case Cause::energy_growth:
            return "energy growth";
          case Cause::clumping:
            return "clumping";
          case Cause::time_step_collapse:
            return "time step collapse";
          default:
            return "unspecified";
        }
    }

    Cause cause;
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
