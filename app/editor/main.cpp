// kinevo: the editor. Everything lives in kinevo_ui; see docs/EDITOR.md.
#include "ui/editor.h"

int main(int argc, char** argv) {
  return kinevo::ui::RunEditor(argc, argv);
}
