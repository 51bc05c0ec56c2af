// kinevo: the editor. The loop is in run_editor.cpp; see docs/EDITOR.md.
#include "app/editor/run_editor.h"

int main(int argc, char** argv) {
  return kinevo::app::RunEditor(argc, argv);
}
