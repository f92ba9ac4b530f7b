#pragma once
// Which links touch the ground after a control period, as both engines of World report it
// (core/physics.cpp, core/physics_mujoco.cpp): per URDF link, the contact links' buttons (the
// foot buttons, in their given order) and whether any other link (the body) touched.
#include <algorithm>
#include <string>
#include <vector>

#include "core/physics.hpp"

namespace gaitlab {

class GroundContacts {
 public:
  // `names` are the contact links (InputError naming an unknown one).
  void init(const MultiBodyModel& model, const std::vector<std::string>& names) {
    is_button_.assign(model.links.size(), false);
    links_.clear();
    for (auto& name : names) {
      const int li = model.link_index(name);
      links_.push_back(li);
      is_button_[li] = true;
    }
    ground_.assign(model.links.size(), false);
    buttons_.assign(names.size(), false);
    body_ = false;
  }
  void clear() {
    std::fill(ground_.begin(), ground_.end(), false);
    std::fill(buttons_.begin(), buttons_.end(), false);
    body_ = false;
  }
  // URDF link `link` touches the ground in this period.
  void touch(int link) {
    ground_[link] = true;
    if (!is_button_[link]) {
      body_ = true;
      return;
    }
    for (std::size_t k = 0; k < links_.size(); ++k)
      if (links_[k] == link) buttons_[k] = true;
  }
  bool touches(int link) const {
    return link >= 0 && link < static_cast<int>(ground_.size()) && ground_[link];
  }
  const std::vector<bool>& buttons() const { return buttons_; }
  bool body() const { return body_; }

 private:
  std::vector<int> links_;  // contact links, as given
  std::vector<bool> is_button_, ground_, buttons_;
  bool body_ = false;
};

}  // namespace gaitlab
