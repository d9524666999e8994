// tp::estimation — navigation validity with hysteresis, as fusion publishes it (NavState.valid).
//
// The filter's own verdict (TrackEkf: initialised and not fix-starved beyond its uncertainty
// limit) can come back with the first fix after an outage; one fix is not yet evidence that the
// fix stream is back, and a vehicle resumed on it may drive on a wrong position. So once the
// published validity is lost it returns only after `required_fixes` consecutive accepted fixes
// (default 10) with the filter valid again; a rejected fix restarts the count. The mission
// itself still needs the operator's resume (guidance pauses on lost navigation).
#pragma once

namespace tp::estimation {

class NavValidity {
 public:
  /// `required_fixes` >= 1.
  explicit NavValidity(int required_fixes = 10)
      : required_(required_fixes < 1 ? 1 : required_fixes) {}

  /// A fix was offered to the filter: accepted or rejected (gate, invalid, stale).
  void on_fix(bool accepted) { run_ = accepted ? run_ + 1 : 0; }

  /// The published validity for the filter's verdict `filter_valid` now.
  bool update(bool filter_valid) {
    if (!filter_valid) {
      valid_ = false;
      run_ = 0;
    } else if (!valid_ && run_ >= required_) {
      valid_ = true;
    }
    return valid_;
  }

  bool valid() const { return valid_; }
  /// Consecutive accepted fixes since validity was lost (or since the last rejected fix).
  int accepted_run() const { return run_; }
  int required() const { return required_; }

 private:
  int required_;
  int run_ = 0;
  bool valid_ = false;
};

}  // namespace tp::estimation
