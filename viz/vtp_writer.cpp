#include "vtp_writer.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>

#include "common/error.h"
#include "io/atomic_file.h"

namespace plateau::viz {

void write_vtp(const std::string& path, const geometry::TriangleMesh& mesh, const std::vector<double>* thickness,
               const VtpOptions& options) {
    if (thickness && thickness->size() != mesh.positions.size())
        throw Error("write_vtp: " + std::to_string(thickness->size()) + " thickness values for " +
                    std::to_string(mesh.positions.size()) + " vertices");
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const auto& p = mesh.positions[i];
        points->SetPoint(static_cast<vtkIdType>(i), p.x, p.y, p.z);
    }
    vtkNew<vtkCellArray> polys;
    polys->AllocateExact(static_cast<vtkIdType>(mesh.triangles.size()),
                         static_cast<vtkIdType>(3 * mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
        const vtkIdType ids[3] = {t[0], t[1], t[2]};
        polys->InsertNextCell(3, ids);
    }
    vtkNew<vtkPolyData> pd;
    pd->SetPoints(points);
    pd->SetPolys(polys);

    auto int_array = [&](const char* name, const std::vector<int>& values) {
        vtkNew<vtkIntArray> a;
        a->SetName(name);
        a->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
        for (size_t i = 0; i < values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), values[i]);
        pd->GetCellData()->AddArray(a);
    };
    int_array("film_id", mesh.triangle_film);
    int_array("region_front", mesh.triangle_front);
    int_array("region_back", mesh.triangle_back);
    pd->GetCellData()->SetActiveScalars("film_id");

    vtkNew<vtkFloatArray> normals;
    normals->SetName("Normals");
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(static_cast<vtkIdType>(mesh.normals.size()));
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        const auto& n = mesh.normals[i];
        normals->SetTuple3(static_cast<vtkIdType>(i), n.x, n.y, n.z);
    }
    pd->GetPointData()->SetNormals(normals);
    if (thickness) {
        vtkNew<vtkDoubleArray> th;
        th->SetName("thickness_nm");
        th->SetNumberOfValues(static_cast<vtkIdType>(thickness->size()));
        for (size_t i = 0; i < thickness->size(); ++i) th->SetValue(static_cast<vtkIdType>(i), (*thickness)[i]);
        pd->GetPointData()->AddArray(th);
        pd->GetPointData()->SetActiveScalars("thickness_nm");
    }
    for (const auto& a : options.point_arrays) {
        const size_t n = mesh.positions.size() * static_cast<size_t>(std::max(1, a.components));
        if ((a.bytes.empty() ? a.values.size() : a.bytes.size()) != n)
            throw Error("write_vtp: array '" + a.name + "' has " +
                        std::to_string(a.bytes.empty() ? a.values.size() : a.bytes.size()) + " values for " +
                        std::to_string(mesh.positions.size()) + " points x " + std::to_string(a.components));
        if (!a.bytes.empty()) {
            vtkNew<vtkUnsignedCharArray> v;
            v->SetName(a.name.c_str());
            v->SetNumberOfComponents(a.components);
            v->SetNumberOfTuples(static_cast<vtkIdType>(mesh.positions.size()));
            std::copy(a.bytes.begin(), a.bytes.end(), v->GetPointer(0));
            pd->GetPointData()->AddArray(v);
        } else {
            vtkNew<vtkFloatArray> v;
            v->SetName(a.name.c_str());
            v->SetNumberOfComponents(a.components);
            v->SetNumberOfTuples(static_cast<vtkIdType>(mesh.positions.size()));
            std::copy(a.values.begin(), a.values.end(), v->GetPointer(0));
            pd->GetPointData()->AddArray(v);
        }
    }
    for (const auto& [key, value] : options.metadata) {
        vtkNew<vtkStringArray> s;
        s->SetName(key.c_str());
        s->InsertNextValue(value);
        pd->GetFieldData()->AddArray(s);
    }

    io::check_writable_destination(path, "--vtp", {".vtp"});
    // VTK writes into memory and the file goes through write_text_file: VTK's own file output
    // crashes (ASCII) or logs pages of messages (binary) when the disk is full.
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetWriteToOutputString(true);
    writer->SetInputData(pd);
    if (options.ascii)
        writer->SetDataModeToAscii();
    else
        writer->SetDataModeToAppended();
    if (writer->Write() != 1 || writer->GetErrorCode() != 0) throw Error(path + ": cannot write the VTK PolyData file");
    io::write_text_file(path, writer->GetOutputString());
}

}  // namespace plateau::viz
